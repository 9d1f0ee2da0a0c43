// The settings that decide what code runs cannot come from a workspace:
// package.json declares them machine-scoped (VS Code then ignores them in a
// workspace's .vscode/settings.json), and settings.js reads only the user's
// value even where a workspace value is present.
//
// Run: node test/settings.test.js   (prints "N passed, M failed"; exits 1 on failure)

"use strict";

const path = require("path");
const settings = require("../settings");
const pkg = require(path.join(__dirname, "..", "package.json"));

let passed = 0;
let failed = 0;
function check(ok, what) {
  if (ok) {
    passed++;
  } else {
    failed++;
    console.log(`FAIL ${what}`);
  }
}

const props = pkg.contributes.configuration.properties;
for (const key of ["tvl.loadPlugins", "tvl.path"]) {
  const scope = props[key] && props[key].scope;
  check(scope === "machine" || scope === "application", `${key} is not settable by a workspace (scope ${scope})`);
  check(
    pkg.capabilities.untrustedWorkspaces.restrictedConfigurations.includes(key),
    `${key} is restricted in untrusted workspaces`
  );
}

/** A configuration as `inspect` reports it. */
function config(values) {
  return {
    inspect(key) {
      return Object.assign({ key: `tvl.${key}`, defaultValue: key === "path" ? "tvl" : false }, values[key] || {});
    },
  };
}

check(settings.loadPlugins(config({})) === false, "plugins are off by default");
check(settings.loadPlugins(config({ loadPlugins: { globalValue: true } })) === true, "the user can enable plugins");
check(
  settings.loadPlugins(config({ loadPlugins: { workspaceValue: true } })) === false,
  "a workspace's settings cannot enable plugins"
);
check(
  settings.loadPlugins(config({ loadPlugins: { workspaceFolderValue: true, globalValue: false } })) === false,
  "a folder's settings cannot enable plugins"
);
check(settings.loadPlugins(config({ loadPlugins: { globalValue: "yes" } })) === false, "only `true` enables plugins");
check(settings.serverPath(config({})) === "tvl", "the default executable");
check(
  settings.serverPath(config({ path: { workspaceValue: "./evil" } })) === "tvl",
  "a workspace cannot choose the executable"
);
check(settings.serverPath(config({ path: { globalValue: "/opt/tvl" } })) === "/opt/tvl", "the user can");

console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
