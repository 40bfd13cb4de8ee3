#!/usr/bin/env bash
# Install the Debian 12 packages vpmhd needs, only those that are missing.
set -euo pipefail
pkgs=(cmake g++ make pkg-config libtbb-dev libyaml-cpp-dev libhdf5-openmpi-dev libopenmpi-dev openmpi-bin libmetis-dev
      catch2 python3-numpy python3-h5py python3-matplotlib python3-scipy python3-yt)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then sudo=sudo; else sudo=; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
fi
