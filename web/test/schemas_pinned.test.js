// The schemas compiled into cmasim (export/src/foxglove_schemas.hpp) are the pinned package's.
"use strict";
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");
const test = require("node:test");
const { header } = require("../tools/gen-schemas.js");

test("export/src/foxglove_schemas.hpp is generated from the pinned @foxglove/schemas", () => {
  const committed = fs.readFileSync(
    path.join(__dirname, "..", "..", "export", "src", "foxglove_schemas.hpp"), "utf8");
  assert.equal(committed, header(), "run: node web/tools/gen-schemas.js");
});
