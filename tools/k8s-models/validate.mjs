// Validates Kubernetes objects against the API schemas of the pinned
// kubernetes-models packages (package.json; install with
// `npm ci --ignore-scripts --prefix tools/k8s-models`).
// Input on stdin: a JSON array of objects (tests/deploy/k8s_check.py renders
// the kustomizations and converts the YAML). Prints one line per object and
// exits 1 if any object fails its schema or has a kind no package knows.
// The schemas check types, formats, enums and required fields; like the API
// server's OpenAPI, they do not reject unknown fields.
import { readFileSync } from "node:fs";

// apiVersion -> module holding the models of that group/version.
function moduleFor(apiVersion) {
  if (apiVersion.startsWith("monitoring.coreos.com/")) {
    return `@kubernetes-models/prometheus-operator/${apiVersion}`;
  }
  return `kubernetes-models/${apiVersion}`;
}

const objects = JSON.parse(readFileSync(0, "utf8"));
let failures = 0;
for (const obj of objects) {
  const name = `${obj.apiVersion} ${obj.kind} ${obj.metadata?.name ?? "(no name)"}`;
  let Model;
  try {
    Model = (await import(moduleFor(String(obj.apiVersion))))[obj.kind];
  } catch {
    Model = undefined;
  }
  if (typeof Model !== "function") {
    console.log(`FAIL ${name}: no schema for this apiVersion/kind`);
    failures++;
    continue;
  }
  try {
    new Model(obj).validate();
    console.log(`ok   ${name}`);
  } catch (e) {
    console.log(`FAIL ${name}: ${e.message}`);
    failures++;
  }
}
console.log(`${objects.length - failures} of ${objects.length} objects valid`);
process.exit(failures ? 1 : 0);
