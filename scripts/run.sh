#!/usr/bin/env bash
# The main job: installs what is missing, builds (Release) and opens the viewer on the default
# lesson. With no display it exports that lesson's figures to ./figures/ instead and says so.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh build
exec build/bin/shadelab "$@"
