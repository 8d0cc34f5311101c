// three.js (ES modules: build/three.core.js and build/three.module.js, which imports it) as one
// classic script that defines `THREE`, so the replay page can inline it and open from file://
// (a page opened from disk cannot import modules from files or from other inline scripts).
// Each module keeps its own function scope; its top-level import/export statements become a
// destructuring of the core's exports and a returned object. The statements are single lines
// in three's builds; anything else is an error here, never a silently broken page.
"use strict";
const fs = require("fs");
const path = require("path");

function names(list) {
  // "A, B as C" -> [["A","A"], ["B","C"]] (local, exported)
  return list.split(",").map((s) => s.trim()).filter(Boolean).map((s) => {
    const m = /^([\w$]+)(?:\s+as\s+([\w$]+))?$/.exec(s);
    if (!m) throw new Error(`bundle-three: cannot read export item '${s}'`);
    return [m[1], m[2] ?? m[1]];
  });
}

function convert(source, file) {
  const out = [];
  const exported = [];
  let importFromCore = null;
  for (const line of source.split("\n")) {
    let m;
    if ((m = /^import\s*\{([^}]*)\}\s*from\s*'\.\/three\.core\.js';\s*$/.exec(line))) {
      importFromCore = names(m[1]);
    } else if ((m = /^export\s*\{([^}]*)\}\s*from\s*'\.\/three\.core\.js';\s*$/.exec(line))) {
      // Re-exports of the core: THREE gets the core's exports anyway.
    } else if ((m = /^export\s*\{([^}]*)\};\s*$/.exec(line))) {
      exported.push(...names(m[1]));
    } else if (/^\s*(import|export)\b/.test(line) || /\bimport\s*\(|import\.meta/.test(line)) {
      throw new Error(`bundle-three: ${file}: unsupported module syntax: ${line.slice(0, 80)}`);
    } else {
      out.push(line);
    }
  }
  return { body: out.join("\n"), exported, importFromCore };
}

function bundle(threeDir) {
  const read = (f) => fs.readFileSync(path.join(threeDir, "build", f), "utf8");
  const version = JSON.parse(fs.readFileSync(path.join(threeDir, "package.json"), "utf8")).version;
  const core = convert(read("three.core.js"), "three.core.js");
  const mod = convert(read("three.module.js"), "three.module.js");
  if (core.importFromCore) throw new Error("bundle-three: the core imports itself?");
  const obj = (list) => "{" + list.map(([local, name]) => `${name}: ${local}`).join(", ") + "}";
  const destructure = (mod.importFromCore ?? []).map(([name, local]) => `${name}: ${local}`).join(", ");
  return `/* three.js ${version} (MIT license, Copyright 2010-2026 Three.js Authors), bundled by web/tools/bundle-three.js */
var THREE = (function () {
"use strict";
const __core = (function () {
${core.body}
return ${obj(core.exported)};
})();
const __module = (function () {
const {${destructure}} = __core;
${mod.body}
return ${obj(mod.exported)};
})();
return Object.freeze(Object.assign({}, __core, __module));
})();
`;
}

module.exports = { bundle };
if (require.main === module) {
  const threeDir = process.argv[2] ?? path.join(__dirname, "..", "node_modules", "three");
  process.stdout.write(bundle(threeDir));
}
