#!/usr/bin/env bash
# Refreshes the committed uPlot copy in frontend/static/vendor from the npm registry (the version pinned in
# package.json). Only needed to update uPlot: the copy is committed and ships inside the package (setup.py maps
# frontend/ to telasto.frontend), so neither `make install` nor a wheel nor the compose image needs npm. After
# running it, commit the vendor folder.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out="$here/static/vendor"
cd "$here"
if [ ! -d node_modules ] || [ package.json -nt node_modules ]; then
  npm install --no-audit --no-fund --loglevel=error
fi
mkdir -p "$out"
cp node_modules/uplot/dist/uPlot.iife.min.js node_modules/uplot/dist/uPlot.min.css "$out/"
cp node_modules/uplot/LICENSE "$out/uPlot.LICENSE"
echo "updated $out (uPlot $(node -p "require('./node_modules/uplot/package.json').version")); commit it"
