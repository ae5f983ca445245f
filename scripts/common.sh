# Shared by ./run.sh and ./test.sh: install what is missing, configure and build.
# Quiet when there is nothing to do; a failing step prints its log.

SH_APT_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libglm-dev libopenimageio-dev openimageio-tools libcli11-dev nlohmann-json3-dev libgtest-dev
  libssl-dev zlib1g-dev
  python3 python3-jsonschema python3-numpy python3-pytest python3-pip python3-venv python3-wheel libtinyobjloader-dev
  clang libclang-rt-14-dev libmpfr-dev libeigen3-dev fonts-dejavu-core
  libegl-dev libgl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri  # bench_peers: Mesa softpipe/llvmpipe over EGL
)

sh_log() { printf '%s\n' "$*"; }

# Installs the Debian packages that are not installed yet (needs root).
sh_ensure_packages() {
  local missing=()
  local p
  for p in "${SH_APT_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  sh_log "installing: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq >/dev/null
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

# sh_build DIR [cmake options...]: configure DIR, then build it (only the
# targets in $SH_TARGETS, when set). DIR is configured when it is new or
# when it was configured with other options than these (kept in
# DIR/.sh_build_options): then afresh (cmake --fresh: options of an earlier
# call that are not given now are forgotten, not kept in the cache), its
# build outputs kept, so only what the new options change is rebuilt. A
# folder configured with the same options is only built (incrementally).
sh_build() {
  local dir=$1
  shift
  local log="$dir.log"
  mkdir -p "$dir"
  local options
  options=$(printf '%s\n' -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@")
  if [ ! -f "$dir/build.ninja" ] || [ "$(cat "$dir/.sh_build_options" 2>/dev/null)" != "$options" ]; then
    local fresh=()
    [ -f "$dir/CMakeCache.txt" ] && fresh=(--fresh) && sh_log "reconfiguring $dir: other options than its last configuration"
    rm -f "$dir/.sh_build_options"
    if ! cmake "${fresh[@]}" -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >"$log" 2>&1; then
      cat "$log"
      sh_log "configuring $dir failed"
      return 1
    fi
    printf '%s\n' "$options" >"$dir/.sh_build_options"
  fi
  local targets=()
  [ -n "${SH_TARGETS:-}" ] && targets=(--target $SH_TARGETS)
  # Ninja (1.11) takes an output as up to date when it is newer than its
  # inputs, so a source changed while its object was being compiled (a merge
  # or checkout during the build) leaves an object of the old text that no
  # later build redoes: a fuzz build once ran an interpreter of the
  # previous fast mode beside the new native code. Such sources get a new
  # mtime, and the build runs again.
  local started="$dir/.sh_build_started" round changed
  for round in 1 2 3; do
    touch "$started"
    if ! cmake --build "$dir" "${targets[@]}" >"$log" 2>&1; then
      grep -v '^\[' "$log" | head -200
      sh_log "building $dir failed (full log: $log)"
      return 1
    fi
    changed=$(sh_sources_newer_than "$started" "$dir" || true)
    [ -z "$changed" ] && return 0
    sh_log "sources changed while $dir was built; building it again: $(tr '\n' ' ' <<<"$changed" | cut -c1-300)"
    tr '\n' '\0' <<<"$changed" | xargs -0 touch
  done
  sh_log "sources keep changing while $dir is built; stop editing the tree and build again"
  return 1
}

# sh_sources_newer_than STAMP DIR: the source files of the tree (the
# current folder; the files git does not ignore when it is a checkout's
# top) changed after STAMP, one per line; DIR, a build folder, is not
# searched.
sh_sources_newer_than() {
  if [ "$(git rev-parse --show-toplevel 2>/dev/null)" = "$(pwd -P)" ]; then
    git ls-files -z --cached --others --exclude-standard |
      xargs -0 -r bash -c 'for f; do [ "$f" -nt "$0" ] && printf "%s\n" "$f"; done; true' "$1"
  else
    find . -path "./${2#./}" -prune -o -path ./.git -prune -o -type f -newer "$1" -print
  fi
}
