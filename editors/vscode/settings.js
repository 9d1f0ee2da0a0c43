// Reading the settings that decide what code runs: `tvl.path` (the executable)
// and `tvl.loadPlugins` (native plugin libraries in the server). Both are
// declared with `"scope": "machine"` in package.json, so VS Code does not
// take them from a workspace's own settings file; this reads them from the
// user's settings only (`inspect(...).globalValue`), so that a value a
// workspace writes into .vscode/settings.json is ignored even by a VS Code
// that would apply it. No `vscode` import: the test runs it in plain node.

"use strict";

/** The user's own value of `key` (or the default), never a workspace's. */
function userSetting(config, key, fallback) {
  const seen = config.inspect(key);
  if (seen && seen.globalValue !== undefined) {
    return seen.globalValue;
  }
  if (seen && seen.defaultValue !== undefined) {
    return seen.defaultValue;
  }
  return fallback;
}

/** Whether the server may load plugins: only a user setting of `true`. */
function loadPlugins(config) {
  return userSetting(config, "loadPlugins", false) === true;
}

/** The executable to run, from the user's settings. */
function serverPath(config) {
  const p = userSetting(config, "path", "tvl");
  return typeof p === "string" && p !== "" ? p : "tvl";
}

module.exports = { userSetting, loadPlugins, serverPath };
