#!/usr/bin/env bash
# Builds oneTBB with -fsanitize=thread from Debian's source package of the installed libtbb-dev
# (same version, Debian's patches applied) into a cache outside the repository, and prints the
# install prefix. ThreadSanitizer needs it: Debian's libtbb.so is not instrumented, so TSan sees
# neither a task's spawn nor its completion and reports every hand-over between a parallel loop
# and its caller as a race (docs/testing.md). About 20 s of build on 2 cores; later runs reuse it.
set -euo pipefail

version=$(dpkg-query -W -f='${Version}' libtbb-dev)
cache="${VSD_CACHE:-$HOME/.cache/vsd}"
prefix="$cache/tbb-tsan/$version"
if [ -f "$prefix/.done" ]; then
  echo "$prefix"
  exit 0
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# A private apt state with deb-src lines, so the machine's own sources are left as they are.
mkdir -p "$work/apt/lists/partial" "$work/apt/cache/archives/partial"
cat >"$work/apt/sources.list" <<'EOF'
deb-src http://deb.debian.org/debian bookworm main
deb-src http://deb.debian.org/debian bookworm-updates main
deb-src http://deb.debian.org/debian-security bookworm-security main
EOF
apt_opts=(-o "Dir::Etc::SourceList=$work/apt/sources.list" -o Dir::Etc::SourceParts=/dev/null
          -o "Dir::State::Lists=$work/apt/lists" -o "Dir::Cache=$work/apt/cache"
          -o APT::Sandbox::User=root)
echo "tbb-tsan: fetching Debian's source of onetbb $version" >&2
apt-get "${apt_opts[@]}" update -qq >&2
(cd "$work" && apt-get "${apt_opts[@]}" source --download-only "onetbb=$version" >/dev/null)
(cd "$work" && dpkg-source -x --no-check onetbb_*.dsc src >/dev/null)

echo "tbb-tsan: building it with -fsanitize=thread into $prefix" >&2
cmake -S "$work/src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTBB_SANITIZE=thread -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBBMALLOC_BUILD=OFF -DTBB_STRICT=OFF \
  -DCMAKE_INSTALL_PREFIX="$prefix" >/dev/null
cmake --build "$work/build" -j "$(nproc)" >/dev/null
cmake --install "$work/build" >/dev/null
touch "$prefix/.done"
echo "$prefix"
