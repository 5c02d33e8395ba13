#!/usr/bin/env bash
# bench/setup.sh - installs what `make bench` needs beyond `make test`'s
# packages (scripts/setup-deps): a C++ compiler, VTK 9 (vtkFlyingEdges3D),
# mricron-data (the ch2.nii.gz MRI template), libmeshoptimizer-dev (the
# simplifier bench_decimate compares with), and for bench/peers.py Debian's
# python3 with numpy, VTK and scikit-image, with apt-get when run as root on
# Debian; otherwise says what is missing. Quiet when all is there.
set -euo pipefail

need=()
have_pkg() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q 'install ok installed'; }
for pkg in gcc g++ make cmake zlib1g-dev python3 libvtk9-dev mricron-data libmeshoptimizer-dev \
           python3-numpy python3-vtk9 python3-skimage; do
  have_pkg "$pkg" || need+=("$pkg")
done

if [ ${#need[@]} -eq 0 ]; then
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "bench/setup.sh: missing Debian packages: ${need[*]}" >&2
  echo "bench/setup.sh: run as root, or: sudo apt-get install ${need[*]}" >&2
  exit 1
fi
echo "bench/setup.sh: installing ${need[*]} (VTK is large; this takes a while)" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${need[@]}"
