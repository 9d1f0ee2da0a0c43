// Tokenizes the examples/*.tvl files and a few edge cases with the real
// TextMate engine VS Code uses (vscode-textmate + the Oniguruma regex engine
// compiled to WebAssembly) and checks that comments, keywords, kinds,
// parameter keys, names and quantities (number and unit apart) get the scopes
// the grammar promises. The expectations come from a separate, plain reading
// of each line, not from the grammar.
//
// Run: node test/grammar.test.js   (prints "N passed, M failed"; exits 1 on failure)

"use strict";

const fs = require("fs");
const path = require("path");
const vsctm = require("vscode-textmate");
const oniguruma = require("vscode-oniguruma");

const root = path.join(__dirname, "..");
const grammarPath = path.join(root, "syntaxes", "tvl.tmLanguage.json");
const examplesDir = path.join(root, "..", "..", "examples");

const KINDS = ["layer", "mass", "mass_spring", "mat", "measured", "rail", "rock", "spring"];
const KEYWORDS = ["tvl", "frequency", "bands", "plugin", "track", "spread", "load", "compare", "sweep", "transfer", "limit", "spectrum", "roughness", "cost", "choose", "profile", "require"];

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

async function loadGrammar() {
  const wasm = fs.readFileSync(path.join(path.dirname(require.resolve("vscode-oniguruma")), "onig.wasm")).buffer;
  await oniguruma.loadWASM(wasm);
  const registry = new vsctm.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
      createOnigString: (s) => new oniguruma.OnigString(s),
    }),
    loadGrammar: async (scopeName) =>
      scopeName === "source.tvl" ? vsctm.parseRawGrammar(fs.readFileSync(grammarPath, "utf8"), grammarPath) : null,
  });
  return registry.loadGrammar("source.tvl");
}

/** Tokenize a whole text; returns, per line, its text and tokens. */
function tokenize(grammar, text) {
  let stack = vsctm.INITIAL;
  return text.split(/\r?\n/).map((line) => {
    const r = grammar.tokenizeLine(line, stack);
    stack = r.ruleStack;
    return { line, tokens: r.tokens };
  });
}

/** The scopes of the character at `index` of a tokenized line. */
function scopesAt(t, index) {
  const tok = t.tokens.find((k) => k.startIndex <= index && index < k.endIndex);
  return tok ? tok.scopes : [];
}

/** Whether every character of `line[start, end)` carries `scope` (a prefix match). */
function covered(t, start, end, scope) {
  for (let i = start; i < end; i++) {
    if (!scopesAt(t, i).some((s) => s === scope || s.startsWith(scope + "."))) {
      return false;
    }
  }
  return true;
}

/** Where the comment of a line starts (outside strings), or -1. */
function commentStart(line) {
  let inString = false;
  for (let i = 0; i < line.length; i++) {
    if (line[i] === '"') inString = !inString;
    else if (line[i] === "#" && !inString) return i;
  }
  return -1;
}

// The grammar's number rule, read independently: digits, an optional
// fraction (not `..`), an optional exponent.
const NUMBER = /^[+-]?(?:\d+(?:\.(?!\.)\d*)?|\.\d+)(?:[eE][+-]?\d+)?/;

/** Check a quantity written at `line[start..]` (up to white space or `..`). */
function checkQuantity(t, start, text, where) {
  const m = NUMBER.exec(text);
  if (!m) return;
  const n = m[0].length;
  check(covered(t, start, start + n, "constant.numeric"), `${where}: number of \`${text}\` is constant.numeric`);
  const unit = text.slice(n);
  if (unit.length > 0) {
    check(
      covered(t, start + n, start + text.length, "keyword.other.unit"),
      `${where}: unit \`${unit}\` of \`${text}\` is keyword.other.unit`
    );
    check(
      !covered(t, start + n, start + n + 1, "constant.numeric"),
      `${where}: unit \`${unit}\` is not part of the number`
    );
  }
}

function checkLine(t, where) {
  const line = t.line;
  const c = commentStart(line);
  if (c >= 0) {
    check(covered(t, c, line.length, "comment.line.number-sign"), `${where}: comment is comment.line.number-sign`);
  }
  const code = c >= 0 ? line.slice(0, c) : line;
  // Words with their offsets.
  const words = [];
  const re = /\S+/g;
  let m;
  while ((m = re.exec(code))) words.push({ text: m[0], start: m.index });
  if (words.length === 0) return;
  const first = words[0].text;
  if (KEYWORDS.includes(first)) {
    check(covered(t, words[0].start, words[0].start + first.length, "keyword.control"), `${where}: \`${first}\` is keyword.control`);
  } else if (KINDS.includes(first)) {
    check(covered(t, words[0].start, words[0].start + first.length, "support.type.kind"), `${where}: \`${first}\` is support.type.kind`);
    if (words[1]) {
      const w = words[1];
      check(covered(t, w.start, w.start + w.text.length, "variable.other.component"), `${where}: \`${w.text}\` is variable.other.component`);
    }
  }
  if (first === "track" && words[1]) {
    const w = words[1];
    check(covered(t, w.start, w.start + w.text.length, "entity.name.type.track"), `${where}: track name \`${w.text}\``);
  }
  if (first === "load" && words[1]) {
    const w = words[1];
    check(covered(t, w.start, w.start + w.text.length, "variable.other.component"), `${where}: load target \`${w.text}\``);
    if (words[2]) checkQuantity(t, words[2].start, words[2].text, where);
  }
  if (first === "compare") {
    for (const w of words.slice(1)) {
      const scope = w.text === "against" ? "keyword.control" : "entity.name.type.track";
      check(covered(t, w.start, w.start + w.text.length, scope), `${where}: \`${w.text}\` in compare is ${scope}`);
    }
  }
  for (const w of words) {
    if (w.text === "<=" || w.text === ">=") {
      // A `require` bound: an operator, not a key.
      check(covered(t, w.start, w.start + 2, "keyword.operator.comparison"), `${where}: \`${w.text}\` is keyword.operator.comparison`);
      continue;
    }
    const eq = w.text.indexOf("=");
    if (eq > 0) {
      check(covered(t, w.start, w.start + eq, "variable.parameter"), `${where}: key \`${w.text.slice(0, eq)}\` is variable.parameter`);
      const value = w.text.slice(eq + 1);
      if (NUMBER.test(value)) checkQuantity(t, w.start + eq + 1, value, where);
    } else if (w.text.includes("..")) {
      const dd = w.text.indexOf("..");
      checkQuantity(t, w.start, w.text.slice(0, dd), where);
      check(covered(t, w.start + dd, w.start + dd + 2, "keyword.operator.range"), `${where}: \`..\` is keyword.operator.range`);
      checkQuantity(t, w.start + dd + 2, w.text.slice(dd + 2), where);
    }
  }
}

/** Exact scopes of a few hand-picked spots. */
function checkCases(grammar) {
  const cases = [
    // [line, substring, occurrence, scope that must be present, scope that must be absent]
    ["track mat_85mm {", "85", "entity.name.type.track", "constant.numeric"],
    ["  mass_spring wagon mass=21300kg f0=3Hz damp=10%", "f0", "variable.parameter", "constant.numeric"],
    ["  mass_spring wagon mass=21300kg f0=3Hz damp=10%", "%", "keyword.other.unit", "constant.numeric"],
    ["  load axle 1e3N phase=90deg", "1e3", "constant.numeric", "keyword.other.unit"],
    ["  load axle 1e3N phase=90deg", "N", "keyword.other.unit", "constant.numeric"],
    ["  layer fill thickness=1.6m rho=2.1t/m^3 E=100MPa", "t/m^3", "keyword.other.unit", null],
    ["  spread angle=26.6° length=2.6m width=0.3m", "°", "keyword.other.unit", null],
    ["  rock floor rho=2700kg/m3 cp=5000m/s coupling=dashpot", "dashpot", "constant.language", "keyword.other.unit"],
    ["frequency 1Hz..500Hz points=600 log", "log", "constant.language.flag", null],
    ["frequency 1Hz..500Hz points=600 log", "..", "keyword.operator.range", "keyword.other.unit"],
    ["plugin \"plugins/libtvl_random_msd.so\"", "libtvl", "string.quoted.double", null],
    ["  random_msd rail mass=60kg  # a plugin kind", "random_msd", "entity.name.type.kind", null],
    ["  random_msd rail mass=60kg  # a plugin kind", "rail", "variable.other.component", null],
    ["  layer ballast thickness=0.6m \\", "\\", "constant.character.escape.line-continuation", null],
    ["      rho=1800kg/m3 E=150MPa", "rho", "variable.parameter", "entity.name.type.kind"],
    ["tvl 1", "1", "constant.numeric", null],
    ["bands third-octave 20Hz..315Hz", "third-octave", "constant.language", null],
    ["  mat mat thickness=85mm s=24MN/m3 # 85 mm, 24 MN/m3", "85 mm", "comment.line.number-sign", "constant.numeric"],
  ];
  for (const [line, sub, want, not] of cases) {
    const t = tokenize(grammar, line)[0];
    const at = line.indexOf(sub);
    const scopes = scopesAt(t, at);
    const where = `case \`${line}\` at \`${sub}\``;
    check(scopes.some((s) => s.startsWith(want)), `${where}: has ${want} (got ${scopes.join(" ")})`);
    if (not) check(!scopes.some((s) => s.startsWith(not)), `${where}: lacks ${not} (got ${scopes.join(" ")})`);
  }
}

async function main() {
  const grammar = await loadGrammar();
  const files = fs.readdirSync(examplesDir).filter((f) => f.endsWith(".tvl")).sort();
  check(files.length >= 4, `found the examples (${files.length})`);
  for (const f of files) {
    const text = fs.readFileSync(path.join(examplesDir, f), "utf8");
    tokenize(grammar, text).forEach((t, i) => checkLine(t, `${f}:${i + 1}`));
  }
  checkCases(grammar);
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed === 0 ? 0 : 1);
}

main().catch((e) => {
  console.error(e);
  console.log(`${passed} passed, ${failed + 1} failed`);
  process.exit(1);
});
