// The tvl extension: starts `tvl lsp` for .tvl files and hands the editor to it.
// Highlighting comes from the TextMate grammar in syntaxes/; everything else
// (diagnostics, hover, completion, go to definition, outline, formatting)
// from the language server.

"use strict";

const vscode = require("vscode");
const { LanguageClient } = require("vscode-languageclient/node");
const settings = require("./settings");

let client;

function serverOptions() {
  const config = vscode.workspace.getConfiguration("tvl");
  // From the user's settings only: a workspace cannot choose what runs.
  const command = settings.serverPath(config);
  return { command, args: ["lsp"] };
}

function clientOptions() {
  const config = vscode.workspace.getConfiguration("tvl");
  return {
    documentSelector: [
      { scheme: "file", language: "tvl" },
      { scheme: "untitled", language: "tvl" },
    ],
    // Plugins are native code: the server loads none unless the user (not a
    // workspace's settings file) sets this.
    initializationOptions: { loadPlugins: settings.loadPlugins(config) },
  };
}

async function start() {
  client = new LanguageClient("tvl", "tvl language server", serverOptions(), clientOptions());
  try {
    await client.start();
  } catch (e) {
    vscode.window.showErrorMessage(
      `Cannot start the tvl language server (\`${serverOptions().command} lsp\`): ${e.message}. ` +
        "Install tvl or set `tvl.path`."
    );
  }
}

async function activate(context) {
  await start();
  context.subscriptions.push(
    vscode.workspace.onDidChangeConfiguration(async (e) => {
      if (e.affectsConfiguration("tvl")) {
        if (client) {
          await client.stop();
        }
        await start();
      }
    }),
    vscode.commands.registerCommand("tvl.restartServer", async () => {
      if (client) {
        await client.stop();
      }
      await start();
    })
  );
}

async function deactivate() {
  if (client) {
    await client.stop();
  }
}

module.exports = { activate, deactivate };
