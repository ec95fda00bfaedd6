// The npgdsl circuits extension: starts `npgc lsp` (the language server of
// npgdsl, docs/editor.md) for .circuit files. The command is the setting
// `npgdsl.server.path` (default `npgc`, found on PATH) with the arguments
// `npgdsl.server.args` (default ["lsp"]); it runs in the first workspace
// folder, so diagnostics name files as `npgc check` run there would.
"use strict";
const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

let client = null;

function serverOptions() {
  const config = vscode.workspace.getConfiguration("npgdsl");
  const command = config.get("server.path") || "npgc";
  const args = config.get("server.args") || ["lsp"];
  const folders = vscode.workspace.workspaceFolders;
  const options = folders && folders.length ? { cwd: folders[0].uri.fsPath } : {};
  return { command, args, transport: TransportKind.stdio, options };
}

function clientOptions() {
  return {
    documentSelector: [
      { scheme: "file", language: "circuit" },
      { scheme: "untitled", language: "circuit" },
    ],
  };
}

async function start() {
  client = new LanguageClient("npgdsl", "npgdsl circuits", serverOptions(), clientOptions());
  await client.start();
}

async function stop() {
  if (client) {
    const c = client;
    client = null;
    await c.stop();
  }
}

async function activate(context) {
  context.subscriptions.push(
    vscode.commands.registerCommand("npgdsl.restartServer", async () => {
      await stop();
      await start();
    }),
    vscode.workspace.onDidChangeConfiguration(async (e) => {
      if (e.affectsConfiguration("npgdsl.server")) {
        await stop();
        await start();
      }
    }),
  );
  try {
    await start();
  } catch (err) {
    vscode.window.showErrorMessage(
      `npgdsl: cannot start \`${serverOptions().command} lsp\` (${err && err.message ? err.message : err}); ` +
        "set npgdsl.server.path to your npgc (e.g. .venv/bin/npgc)",
    );
  }
}

function deactivate() {
  return stop();
}

module.exports = { activate, deactivate, serverOptions, clientOptions };
