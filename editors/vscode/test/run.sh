#!/usr/bin/env bash
# Install the extension's dev dependencies (from the lock file when there is
# one) and run the grammar test with the real TextMate engine.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -f package-lock.json ]; then
  npm ci --no-audit --no-fund
else
  npm install --no-audit --no-fund
fi
node test/grammar.test.js
node test/settings.test.js
