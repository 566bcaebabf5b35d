"""Test set-up of tcf-fcl: skip when python-fcl is absent."""

from __future__ import annotations

import pytest

pytest.importorskip("fcl")  # skip only when the package is absent; a broken install fails

