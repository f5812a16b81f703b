# The common start of the case tests (sourced after `set -uo pipefail`): the project's root as the
# working directory ($root), a scratch directory removed on exit ($scratch), and fail(), which
# prints a failure and records it in $status (the test exits with it).
root=$(cd "$(dirname "$0")/../.." && pwd)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cd "$root" || exit 1
status=0
fail() { echo "FAIL: $*"; status=1; }
