"""Test set-up of tcf-coal: skip when coal is absent."""

from __future__ import annotations

import pytest

pytest.importorskip("coal")  # skip only when the package is absent; a broken install fails

