#!/usr/bin/env bash
# package.consumer: installs this build into a fresh prefix and uses it as a program outside the
# source tree would: examples/cpp-consumer built through find_package(mscale) and through
# pkg-config, both run on a real mesh and checked against the installed `mscale info`.
# The build passes its settings in the environment (see CMakeLists.txt); exit 77 = skipped.
set -euo pipefail

fail() { echo "package.consumer: $*" >&2; exit 1; }

data=${MSCALE_DATA_DIR:-$MSCALE_CONFIGURED_DATA_DIR}
scan=$data/meshes/fandisk.obj
if [ ! -f "$scan" ]; then
  echo "package.consumer: $scan is absent; skipping"
  exit 77
fi

# A fixed folder per build (not mktemp): the consumer's compile lines stay the same from run to
# run, so that a compiler cache can serve them.
work=${TMPDIR:-/tmp}/mscale-package-$(printf '%s' "$MSCALE_BUILD_DIR" | md5sum | cut -c1-12)
rm -rf "$work"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work"
prefix=$work/prefix
libdir=$prefix/$MSCALE_INSTALL_LIBDIR

cmake --install "$MSCALE_BUILD_DIR" --prefix "$prefix" >"$work/install.log"
for f in bin/mscale include/mscale/core/point_set.h include/mscale/pcl.h \
         "$MSCALE_INSTALL_LIBDIR/cmake/mscale/mscaleConfig.cmake" \
         "$MSCALE_INSTALL_LIBDIR/cmake/mscale/mscaleConfigVersion.cmake" \
         "$MSCALE_INSTALL_LIBDIR/cmake/mscale/mscaleTargets.cmake" \
         "$MSCALE_INSTALL_LIBDIR/pkgconfig/mscale.pc" "$MSCALE_INSTALL_LIBDIR/mscale/libmscale_vdb.so"; do
  [ -f "$prefix/$f" ] || fail "$f was not installed"
done
for m in $MSCALE_MODULES; do
  [ -f "$libdir/libmscale_$m.a" ] || fail "lib/libmscale_$m.a was not installed"
done

# A copy of the example, so that nothing can reach into the source tree by a relative path.
cp -r "$MSCALE_SOURCE_DIR/examples/cpp-consumer" "$work/src"
launcher=()
[ -n "${MSCALE_LAUNCHER:-}" ] && launcher=("-DCMAKE_CXX_COMPILER_LAUNCHER=$MSCALE_LAUNCHER")
if ! cmake -S "$work/src" -B "$work/cmake" -G Ninja -DCMAKE_BUILD_TYPE="$MSCALE_BUILD_TYPE" \
       -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$CXX" -DCMAKE_C_COMPILER="$CC" "${launcher[@]}" \
       >"$work/configure.log" 2>&1; then
  cat "$work/configure.log"
  fail "find_package(mscale) failed against $prefix"
fi
grep -qx "mscale_DIR:PATH=$libdir/cmake/mscale" "$work/cmake/CMakeCache.txt" ||
  fail "find_package(mscale) did not take the package in $prefix: $(grep '^mscale_DIR' "$work/cmake/CMakeCache.txt")"
cmake --build "$work/cmake" >"$work/build.log" 2>&1 || { cat "$work/build.log"; fail "the CMake consumer did not build"; }
# The package must be whole: no compile or link line may name the source or build tree.
if grep -F -q -e "$MSCALE_SOURCE_DIR" -e "$MSCALE_BUILD_DIR" "$work/cmake/build.ninja"; then
  fail "the consumer's build names the source or build tree: $(grep -F -o -m1 -e "$MSCALE_SOURCE_DIR" -e "$MSCALE_BUILD_DIR" "$work/cmake/build.ninja")"
fi

export PKG_CONFIG_PATH=$libdir/pkgconfig
pc_flags=$("$PKG_CONFIG" --cflags --libs mscale) || fail "pkg-config --cflags --libs mscale failed"
echo "pkg-config --cflags --libs mscale: $pc_flags"
cache=()
[ -n "${MSCALE_LAUNCHER:-}" ] && cache=("$MSCALE_LAUNCHER")
# shellcheck disable=SC2046  # the flags are words
"${cache[@]}" "$CXX" -std=c++17 -O2 $("$PKG_CONFIG" --cflags mscale) -c "$work/src/main.cpp" -o "$work/main.o" >"$work/pc.log" 2>&1 ||
  { cat "$work/pc.log"; fail "main.cpp did not compile with pkg-config --cflags mscale"; }
pc_libs=$("$PKG_CONFIG" --libs mscale)
# shellcheck disable=SC2086
"$CXX" "$work/main.o" -o "$work/pc_consumer" $pc_libs >"$work/pc.log" 2>&1 ||
  { cat "$work/pc.log"; fail "the consumer did not link with: pkg-config --libs mscale = $pc_libs"; }
# The example pulls in only the modules it calls; linked with every object of every module, the
# Libs must resolve what the others need too (OpenVDB, Imath, METIS, ...).
# shellcheck disable=SC2086
"$CXX" "$work/main.o" -o "$work/pc_whole" -Wl,--whole-archive $pc_libs -Wl,--no-whole-archive >"$work/pc.log" 2>&1 ||
  { cat "$work/pc.log"; fail "every module linked whole does not resolve with: pkg-config --libs mscale = $pc_libs"; }

"$work/cmake/mscale_consumer" "$scan" "$work/a.h5" >"$work/cmake.out" || fail "the CMake consumer exited with $?"
"$work/pc_consumer" "$scan" "$work/b.h5" >"$work/pc.out" || fail "the pkg-config consumer exited with $?"
cat "$work/cmake.out"

# What the library reports against what the installed CLI reads from the same file.
"$prefix/bin/mscale" info "$scan" >"$work/info.out"
expect=$(awk '$1 == "points" {print $2}' "$work/info.out")
spacing=$(awk '$1 == "spacing" {print $2}' "$work/info.out")
[ -n "$expect" ] || fail "no point count in mscale info: $(cat "$work/info.out")"
grep -qx "points $expect" "$work/cmake.out" || fail "the consumer read other than the $expect points of mscale info"
grep -qx "spacing $spacing" "$work/cmake.out" || fail "the consumer's spacing is not mscale info's $spacing"
grep -qx "analysed points $expect" "$work/cmake.out" || fail "the analysis did not cover the $expect points"
[ -f "$work/a.h5" ] || fail "the analysis wrote no $work/a.h5"
[ ! -e "$work/a.h5.work" ] || fail "the analysis left its work folder $work/a.h5.work"
# The installed CLI loads the installed OpenVDB module (relative to bin/), not the build tree's.
LD_DEBUG=files "$prefix/bin/mscale" curvature "$scan" --engine vdb --radii 0.1 --voxels-per-radius 6 \
  -o "$work/vdb.h5" --quiet 2>"$work/vdb.log" || { cat "$work/vdb.log"; fail "mscale curvature --engine vdb failed"; }
loaded=$(sed -n 's/.*file=\([^ ]*libmscale_vdb\.so\) .*dynamically loaded.*/\1/p' "$work/vdb.log" | head -1)
[ -n "$loaded" ] && [ "$(realpath "$loaded")" = "$(realpath "$libdir/mscale/libmscale_vdb.so")" ] ||
  fail "the installed mscale did not load $libdir/mscale/libmscale_vdb.so but '${loaded}'"
# Same sources, same libraries: the two builds must print the same.
diff "$work/cmake.out" "$work/pc.out" >&2 || fail "the pkg-config build printed other results than the CMake build"
echo "package.consumer: installed, found, built twice (CMake, pkg-config) and run: $expect points"
