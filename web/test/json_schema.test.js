// The validator itself must reject what it should (a validator that passes everything would make
// the MCAP check meaningless).
"use strict";
const assert = require("node:assert/strict");
const test = require("node:test");
const schemas = require("@foxglove/schemas/jsonschema");
const { validate } = require("./json_schema.js");

const t0 = { sec: 1, nsec: 5 };
const log = { timestamp: t0, level: 3, message: "m", name: "n", file: "f", line: 0 };

test("a valid foxglove.Log passes", () => {
  assert.deepEqual(validate(schemas.Log, log), []);
});
test("missing, unknown, mistyped, out-of-range and non-enum fields fail", () => {
  const { line, ...noLine } = log;
  assert.equal(line, 0);
  assert.ok(validate(schemas.Log, noLine).some((e) => e.includes("missing required line")));
  assert.ok(validate(schemas.Log, { ...log, extra: 1 }).some((e) => e.includes("unknown")));
  assert.ok(validate(schemas.Log, { ...log, message: 3 }).length > 0);
  assert.ok(validate(schemas.Log, { ...log, timestamp: { sec: 1, nsec: 1e9 } }).length > 0);
  assert.ok(validate(schemas.Log, { ...log, level: 9 }).length > 0);
  assert.ok(validate(schemas.Log, { ...log, line: 1.5 }).length > 0);
});
test("base64 is checked", () => {
  const img = { timestamp: t0, frame_id: "c", data: "iVBORw0KGgo=", format: "png" };
  assert.deepEqual(validate(schemas.CompressedImage, img), []);
  assert.ok(validate(schemas.CompressedImage, { ...img, data: "not base64!" }).length > 0);
});
