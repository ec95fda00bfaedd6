// Tokenizes .circuit files with the real TextMate engine of VS Code
// (vscode-textmate + vscode-oniguruma) and checks the grammar on each:
// every token that is not whitespace has a scope besides the root scope
// (source.circuit), and no token has an `invalid.*` scope.
//
//   node test/grammar.test.js [--modules DIR] [--json OUT] FILE...
//
// DIR is the folder holding node_modules (default: this package's own);
// OUT receives every token as {file, line, start, end, scopes} (0-based
// line, character offsets), for tests/test_editor_grammar.py to compare
// with the language's own lexer.
// Prints one line per problem and a closing "N passed, M failed" line;
// exits 1 when any file fails.
"use strict";
const fs = require("fs");
const path = require("path");

const args = process.argv.slice(2);
let modules = path.join(__dirname, "..");
let jsonOut = null;
const files = [];
for (let i = 0; i < args.length; i++) {
  if (args[i] === "--modules") modules = args[++i];
  else if (args[i] === "--json") jsonOut = args[++i];
  else files.push(args[i]);
}
const dump = [];
const need = (name) => require(require.resolve(name, { paths: [modules] }));
const vsctm = need("vscode-textmate");
const oniguruma = need("vscode-oniguruma");

const GRAMMAR = path.join(__dirname, "..", "syntaxes", "circuit.tmLanguage.json");
const ROOT_SCOPE = "source.circuit";

async function load() {
  const wasm = fs.readFileSync(require.resolve("vscode-oniguruma/release/onig.wasm", { paths: [modules] }));
  await oniguruma.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength));
  const registry = new vsctm.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
      createOnigString: (s) => new oniguruma.OnigString(s),
    }),
    loadGrammar: async (scopeName) => {
      if (scopeName !== ROOT_SCOPE) return null;
      return vsctm.parseRawGrammar(fs.readFileSync(GRAMMAR, "utf8"), GRAMMAR);
    },
  });
  return registry.loadGrammar(ROOT_SCOPE);
}

function check(grammar, file) {
  const problems = [];
  const scopes = new Set();
  const lines = fs.readFileSync(file, "utf8").split(/\r?\n/);
  let tokens = 0;
  let stack = vsctm.INITIAL;
  lines.forEach((line, i) => {
    const r = grammar.tokenizeLine(line, stack);
    for (const t of r.tokens) {
      const text = line.substring(t.startIndex, t.endIndex);
      if (jsonOut) dump.push({ file, line: i, start: t.startIndex, end: t.endIndex, scopes: t.scopes });
      if (!text.trim()) continue;
      tokens++;
      t.scopes.forEach((s) => scopes.add(s));
      const where = `${file}:${i + 1}:${t.startIndex + 1}`;
      if (t.scopes.length < 2 || t.scopes.every((s) => s === ROOT_SCOPE)) {
        problems.push(`${where}: ${JSON.stringify(text)} has only the root scope`);
      }
      const bad = t.scopes.find((s) => s.startsWith("invalid"));
      if (bad) problems.push(`${where}: ${JSON.stringify(text)} is scoped ${bad}`);
    }
    stack = r.ruleStack;
  });
  return { problems, tokens, scopes };
}

(async () => {
  const grammar = await load();
  if (!grammar) throw new Error(`cannot load ${GRAMMAR}`);
  let passed = 0;
  let failed = 0;
  let tokens = 0;
  const scopes = new Set();
  for (const f of files) {
    const r = check(grammar, f);
    tokens += r.tokens;
    r.scopes.forEach((s) => scopes.add(s));
    if (r.problems.length) {
      failed++;
      r.problems.forEach((p) => console.log(p));
    } else {
      passed++;
    }
  }
  if (jsonOut) fs.writeFileSync(jsonOut, JSON.stringify(dump));
  console.log(`tokens: ${tokens}; scopes: ${[...scopes].sort().join(" ")}`);
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed || files.length === 0 ? 1 : 0);
})().catch((e) => {
  console.error(e);
  process.exit(2);
});
