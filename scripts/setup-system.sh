#!/usr/bin/env bash
# Installs the Debian packages the tcf stack needs (run as root; idempotent).
#  - libusb-1.0-0: open3d's import fails without it.
#  - mesa-vulkan-drivers >= 24.3 (lavapipe, a CPU Vulkan driver with VK_KHR_external_semaphore_fd)
#    for SAPIEN's renderer on machines without a GPU; Debian 12 has it only in bookworm-backports.
#  - libvulkan1: the Vulkan loader.
#  - chromium: the headless browser the report tests load report.html / results.html in.
set -euo pipefail

need=()
dpkg -s libusb-1.0-0 >/dev/null 2>&1 || need+=(libusb-1.0-0)
dpkg -s libvulkan1 >/dev/null 2>&1 || need+=(libvulkan1)
dpkg -s chromium >/dev/null 2>&1 || need+=(chromium)

mesa_ok() {
  local v
  v=$(dpkg-query -W -f='${Version}' mesa-vulkan-drivers 2>/dev/null) || return 1
  dpkg --compare-versions "${v#*:}" ge 24.3
}

if [ ${#need[@]} -eq 0 ] && mesa_ok; then
  echo "system packages: already installed"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "setup-system.sh: missing Debian packages (${need[*]} mesa-vulkan-drivers>=24.3); run 'make system' as root or install them with apt-get" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
codename=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
mesa_target=()
if [ "$codename" = "bookworm" ]; then
  if ! grep -rqs "bookworm-backports" /etc/apt/sources.list /etc/apt/sources.list.d/; then
    echo "deb http://deb.debian.org/debian bookworm-backports main" > /etc/apt/sources.list.d/tcf-bookworm-backports.list
  fi
  mesa_target=(-t bookworm-backports)
fi
apt-get update -qq
[ ${#need[@]} -eq 0 ] || apt-get install -y -qq --no-install-recommends "${need[@]}"
mesa_ok || apt-get install -y -qq --no-install-recommends "${mesa_target[@]}" mesa-vulkan-drivers
mesa_ok || { echo "setup-system.sh: mesa-vulkan-drivers >= 24.3 could not be installed" >&2; exit 1; }
echo "system packages: installed"
