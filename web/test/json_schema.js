// A small JSON-schema validator: the subset Foxglove's published schemas and cmasim's own use
// (type, properties, required, items, oneOf, const, minimum, maximum, contentEncoding base64,
// $ref to #/$defs/...). Stricter than JSON Schema in one way, on purpose: a property the schema
// does not list is an error (a misspelt field would otherwise pass and be ignored by Foxglove).
"use strict";

const BASE64 = /^[A-Za-z0-9+/]*={0,2}$/;

function typeOk(type, v) {
  switch (type) {
    case "object":
      return v !== null && typeof v === "object" && !Array.isArray(v);
    case "array":
      return Array.isArray(v);
    case "string":
      return typeof v === "string";
    case "number":
      return typeof v === "number" && Number.isFinite(v);
    case "integer":
      return typeof v === "number" && Number.isInteger(v);
    case "boolean":
      return typeof v === "boolean";
    case "null":
      return v === null;
    default:
      throw new Error(`validator: unsupported type ${type}`);
  }
}

const KNOWN = new Set(["title", "description", "$comment", "type", "properties", "required",
  "items", "oneOf", "const", "minimum", "maximum", "contentEncoding", "$ref", "$defs"]);

// Returns a list of error strings (empty: valid).
function validate(schema, value, root = schema, path = "$", errors = []) {
  for (const k of Object.keys(schema)) {
    if (!KNOWN.has(k)) throw new Error(`validator: unsupported keyword ${k} at ${path}`);
  }
  if (schema.$ref !== undefined) {
    const m = /^#\/\$defs\/(.+)$/.exec(schema.$ref);
    if (!m || !root.$defs || !root.$defs[m[1]]) throw new Error(`validator: bad $ref ${schema.$ref}`);
    validate(root.$defs[m[1]], value, root, path, errors);
  }
  if (schema.type !== undefined && !typeOk(schema.type, value)) {
    errors.push(`${path}: expected ${schema.type}, got ${JSON.stringify(value)?.slice(0, 40)}`);
    return errors;
  }
  if (schema.const !== undefined && value !== schema.const) {
    errors.push(`${path}: expected ${JSON.stringify(schema.const)}`);
  }
  if (schema.minimum !== undefined && typeof value === "number" && value < schema.minimum) {
    errors.push(`${path}: ${value} < minimum ${schema.minimum}`);
  }
  if (schema.maximum !== undefined && typeof value === "number" && value > schema.maximum) {
    errors.push(`${path}: ${value} > maximum ${schema.maximum}`);
  }
  if (schema.contentEncoding !== undefined) {
    if (schema.contentEncoding !== "base64") throw new Error("validator: unsupported encoding");
    if (typeof value !== "string" || value.length % 4 !== 0 || !BASE64.test(value)) {
      errors.push(`${path}: not base64`);
    }
  }
  if (schema.oneOf !== undefined) {
    const matching = schema.oneOf.filter((s) => validate(s, value, root, path, []).length === 0);
    if (matching.length !== 1) {
      errors.push(`${path}: ${JSON.stringify(value)} matches ${matching.length} of oneOf`);
    }
  }
  if (schema.properties !== undefined && typeOk("object", value)) {
    for (const r of schema.required ?? []) {
      if (!(r in value)) errors.push(`${path}: missing required ${r}`);
    }
    for (const [k, v] of Object.entries(value)) {
      const s = schema.properties[k];
      if (s === undefined) errors.push(`${path}: unknown property ${k}`);
      else validate(s, v, root, `${path}.${k}`, errors);
    }
  }
  if (schema.items !== undefined && Array.isArray(value)) {
    value.forEach((v, i) => validate(schema.items, v, root, `${path}[${i}]`, errors));
  }
  return errors;
}

module.exports = { validate };
