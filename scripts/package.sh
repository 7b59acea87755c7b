#!/usr/bin/env bash
# Builds the Debian package cmracd_<version>_<arch>.deb (cmake/Package.cmake,
# docs/service.md) and lists what is in it. Exits non-zero on any failure.
#   package.sh                 configure and build build/pkg (Release, no tests
#                              or benchmarks), package into build/pkg
#   package.sh --reuse DIR     package an already built tree (CI: build/release)
#                              into DIR, without building anything
# Install it with `apt install ./build/pkg/cmracd_*.deb` (README.md "Set up a
# bench PC").
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "${1:-}" = "--reuse" ]; then
  [ $# -eq 2 ] || { echo "usage: package.sh [--reuse BUILD_DIR]" >&2; exit 2; }
  build=$2
  [ -f "$build/CPackConfig.cmake" ] || { echo "package.sh: $build is not a configured build tree" >&2; exit 1; }
else
  [ $# -eq 0 ] || { echo "usage: package.sh [--reuse BUILD_DIR]" >&2; exit 2; }
  bash scripts/install_deps.sh
  build=build/pkg
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMRACD_BUILD_TESTS=OFF -DCMRACD_BUILD_BENCH=OFF >/dev/null
  # The installed programs only (cmake/Install.cmake); cmracctl where it exists.
  targets=(cmracd cmracd-ident)
  if cmake --build "$build" --target help | grep -q '^cmracctl:'; then targets+=(cmracctl); fi
  cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"
fi

# A stale package of another version must not be listed as this one.
rm -f "$build"/cmracd_*.deb
cpack --config "$build/CPackConfig.cmake" -G DEB -B "$build" >"$build/cpack.log" 2>&1 || {
  cat "$build/cpack.log" >&2
  echo "package.sh: cpack failed" >&2
  exit 1
}
debs=("$build"/cmracd_*.deb)
[ -f "${debs[0]}" ] || { cat "$build/cpack.log" >&2; echo "package.sh: cpack made no cmracd_*.deb" >&2; exit 1; }
deb=${debs[0]}

dpkg-deb -I "$deb"
dpkg-deb -c "$deb"
# What the package must hold, whatever else changes.
contents=$(dpkg-deb -c "$deb")
for f in ./usr/bin/cmracd ./usr/bin/cmracd-ident ./lib/systemd/system/cmracd@.service \
         ./usr/lib/sysusers.d/cmracd.conf ./etc/cmracd/water_brake.yaml ./usr/share/doc/cmracd/service.md; do
  grep -q " $f\$" <<<"$contents" || { echo "package.sh: $deb lacks $f" >&2; exit 1; }
done
for f in /etc/cmracd/water_brake.yaml /etc/cmracd/air_heater.yaml; do
  dpkg-deb --ctrl-tarfile "$deb" | tar -xO ./conffiles | grep -qx "$f" ||
    { echo "package.sh: $f is not a conffile" >&2; exit 1; }
done
echo "package.sh: $deb"
