// extension.js with a stand-in `vscode` and language client: activating it
// starts a client on the configured command (`npgc lsp` by default) over
// stdio for `circuit` documents; a configuration change restarts it.
//
//   node test/extension.test.js        (prints "N passed, M failed")
"use strict";
const Module = require("module");
const assert = require("assert");
const path = require("path");

const events = [];
let settings = {};
let onConfig = null;
const vscode = {
  workspace: {
    getConfiguration: (section) => ({ get: (key) => settings[`${section}.${key}`] }),
    workspaceFolders: [{ uri: { fsPath: "/work/project" } }],
    onDidChangeConfiguration: (f) => ((onConfig = f), { dispose() {} }),
  },
  commands: { registerCommand: (name) => (events.push(["command", name]), { dispose() {} }) },
  window: { showErrorMessage: (m) => events.push(["error", m]) },
};
class LanguageClient {
  constructor(id, name, server, client) {
    events.push(["new", id, server, client]);
  }
  start() {
    events.push(["start"]);
    return Promise.resolve();
  }
  stop() {
    events.push(["stop"]);
    return Promise.resolve();
  }
}
const load = Module._load;
Module._load = function (request, ...rest) {
  if (request === "vscode") return vscode;
  if (request === "vscode-languageclient/node") return { LanguageClient, TransportKind: { stdio: 0 } };
  return load.call(this, request, ...rest);
};
const ext = require(path.join(__dirname, "..", "extension.js"));

let passed = 0;
let failed = 0;
async function test(name, f) {
  try {
    await f();
    passed++;
  } catch (e) {
    failed++;
    console.log(`FAIL ${name}: ${e.message}`);
  }
}

(async () => {
  await test("activate starts `npgc lsp` over stdio in the workspace folder", async () => {
    const context = { subscriptions: [] };
    await ext.activate(context);
    const made = events.find((e) => e[0] === "new");
    assert.ok(made, "no client");
    assert.deepStrictEqual(made[2], { command: "npgc", args: ["lsp"], transport: 0, options: { cwd: "/work/project" } });
    assert.deepStrictEqual(made[3].documentSelector.map((d) => d.language), ["circuit", "circuit"]);
    assert.ok(events.some((e) => e[0] === "start"));
    assert.ok(events.some((e) => e[0] === "command" && e[1] === "npgdsl.restartServer"));
    assert.strictEqual(context.subscriptions.length, 2);
  });
  await test("a new server path restarts the client with it", async () => {
    events.length = 0;
    settings = { "npgdsl.server.path": "/opt/venv/bin/npgc" };
    await onConfig({ affectsConfiguration: (s) => s === "npgdsl.server" });
    assert.deepStrictEqual(events.map((e) => e[0]), ["stop", "new", "start"]);
    assert.strictEqual(events[1][2].command, "/opt/venv/bin/npgc");
    assert.deepStrictEqual(events[1][2].args, ["lsp"]);
  });
  await test("other settings leave the client alone", async () => {
    events.length = 0;
    await onConfig({ affectsConfiguration: () => false });
    assert.deepStrictEqual(events, []);
  });
  await test("deactivate stops the client", async () => {
    events.length = 0;
    await ext.deactivate();
    assert.deepStrictEqual(events.map((e) => e[0]), ["stop"]);
  });
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
})();
