# `shadelab bench --llvmpipe`: shadelab and Mesa's llvmpipe on bench-sphere 64 (EGL surfaceless,
# no X server needed). Checks the records it writes, not its timings: both renderers drew every
# method, llvmpipe's errors against the reference are the lecture's order (flat > Gouraud >
# Phong), and its Phong error is the figure a float GL rasterizer reaches (issue 3: 0.0012).
source "$3/common.sh"

"$SHADELAB" bench --llvmpipe --quick --repeats 2 --no-progress --json side.json > table.txt
cat table.txt
"$CHECK" llvmpipe-bench side.json

set +e
msg=$("$SHADELAB" bench --llvmpipe --threads 2 2>&1 >/dev/null)
code=$?
set -e
[ "$code" -eq 1 ] || { echo "FAIL: --llvmpipe --threads 2 exited $code"; exit 1; }
[ "$(echo "$msg" | wc -l)" -eq 1 ] && echo "$msg" | grep -q -- "--threads" || { echo "FAIL: message: $msg"; exit 1; }
echo "llvmpipe_bench_test: ok"
