#!/usr/bin/env bash
# install_test.sh CMAKE BUILD_DIR SOURCE_DIR VERSION BINDIR PKGLIBDIR DATADIR
# Installs BUILD_DIR into a temporary prefix and checks what a user of the installed
# hexplan sees (tests/install/CMakeLists.txt). Every wait is bounded; the server it starts
# is always stopped.
set -euo pipefail
cmake=$1 build=$2 src=$3 version=$4 bindir=$5 pkglibdir=$6 datadir=$7
unset HEXPLAN_ROOT
tmp=$(mktemp -d)
server=""
# Stops the server: SIGTERM, at most 10 s for it to exit, then SIGKILL (so `wait` returns).
stop_server() {
  [ -n "$server" ] || return 0
  kill "$server" 2>/dev/null || true
  for _ in $(seq 1 100); do kill -0 "$server" 2>/dev/null || break; sleep 0.1; done
  kill -9 "$server" 2>/dev/null || true
  wait "$server" 2>/dev/null || true
  server=""
}
cleanup() {
  stop_server
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "install test: $*" >&2; exit 1; }

prefix=$tmp/prefix
"$cmake" --install "$build" --prefix "$prefix" >/dev/null
bin=$prefix/$bindir/hexplan
[ -x "$bin" ] || fail "no $bindir/hexplan in the prefix"
[ -f "$prefix/$pkglibdir/hexplan-render.so" ] || fail "no $pkglibdir/hexplan-render.so in the prefix"
for d in web maps assets; do [ -d "$prefix/$datadir/$d" ] || fail "no $datadir/$d in the prefix"; done

# The version is CMake's project(VERSION).
[ "$("$bin" --version)" = "hexplan $version" ] || fail "--version printed \"$("$bin" --version)\", not \"hexplan $version\""
# The binary does not load the renderer's OSMesa at start (it opens the module when drawing).
if ldd "$bin" | grep -i osmesa; then fail "the installed binary links OSMesa"; fi

# Serve from another folder, on a free port.
elsewhere=$tmp/elsewhere
mkdir -p "$elsewhere"
cd "$elsewhere"
# The log exists before the server starts: the first read below must not race its creation.
: >"$tmp/serve.log"
"$bin" serve --host 127.0.0.1 --port 0 --maps-dir "$tmp/user-maps" >"$tmp/serve.log" 2>&1 &
server=$!
port=""
for _ in $(seq 1 100); do
  port=$(sed -n 's|^hexplan serve: ready at http://127.0.0.1:\([0-9]*\)/ .*|\1|p' "$tmp/serve.log")
  [ -n "$port" ] && break
  kill -0 "$server" 2>/dev/null || fail "serve exited: $(cat "$tmp/serve.log")"
  sleep 0.1
done
[ -n "$port" ] || fail "serve printed no ready line within 10 s: $(cat "$tmp/serve.log")"

# GET PATH through bash's /dev/tcp (a fresh Debian has no curl): the body goes to FILE,
# the status code is printed.
get() {
  local path=$1 out=$2 reply=$tmp/reply
  exec 3<>"/dev/tcp/127.0.0.1/$port"
  printf 'GET %s HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n' "$path" >&3
  timeout 10 cat <&3 >"$reply" || true
  exec 3<&- 3>&-
  # headers end at the first empty line; the body is everything after it
  sed '1,/^\r$/d' "$reply" >"$out"
  head -n1 "$reply" | cut -d' ' -f2
}

[ "$(get / "$tmp/index")" = 200 ] || fail "GET / did not answer 200"
cmp -s "$tmp/index" "$src/web/index.html" || fail "GET / is not the installed web/index.html"

[ "$(get /api/maps "$tmp/maps")" = 200 ] || fail "GET /api/maps did not answer 200"
for f in "$src"/maps/*.json; do
  name=$(basename "$f" .json)
  grep -q "\"name\": *\"$name\"" "$tmp/maps" || fail "GET /api/maps does not list the built-in map $name: $(cat "$tmp/maps")"
done
[ "$(get /api/maps/hole "$tmp/hole")" = 200 ] || fail "GET /api/maps/hole did not answer 200"
grep -q '"name": *"hole"' "$tmp/hole" || fail "GET /api/maps/hole is not the hole map: $(head -c 300 "$tmp/hole")"

stop_server

# A picture from the installed binary, drawn by the installed module.
timeout 120 "$bin" plan --map flat --method free-gait --out "$tmp/plan.json" 2>/dev/null
timeout 120 "$bin" render --plan "$tmp/plan.json" --view gait --size 320x120 --out "$tmp/gait.png" 2>/dev/null
[ "$(head -c 8 "$tmp/gait.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "render wrote no PNG"

# Without its data the installed binary refuses to serve, naming where it looked.
bare=$tmp/bare
mkdir -p "$bare/$bindir"
cp "$bin" "$bare/$bindir/"
# (at most 30 s: a serve that starts anyway is stopped by timeout, exit status 124)
rc=0
timeout 30 "$bare/$bindir/hexplan" serve --host 127.0.0.1 --port 0 --maps-dir "$tmp/user-maps" >"$tmp/bare.log" 2>&1 || rc=$?
if [ "$rc" = 0 ] || [ "$rc" = 124 ]; then
  fail "serve without its data started (exit status $rc)"
fi
grep -q "looked in .*$bare/$datadir" "$tmp/bare.log" || fail "serve without its data did not say where it looked: $(cat "$tmp/bare.log")"

# Without its renderer module it still plans, and refuses to draw, naming where it looked.
mkdir -p "$(dirname "$bare/$datadir")"
cp -r "$prefix/$datadir" "$bare/$datadir"
"$bare/$bindir/hexplan" methods >/dev/null || fail "methods failed without the renderer module"
if "$bare/$bindir/hexplan" render --plan "$tmp/plan.json" --out "$tmp/none.png" 2>"$tmp/bare.log"; then
  fail "render without the renderer module succeeded"
fi
grep -q "hexplan-render.so is missing; looked in .*$bare/$pkglibdir/hexplan-render.so" "$tmp/bare.log" ||
  fail "render without the module did not say where it looked: $(cat "$tmp/bare.log")"
