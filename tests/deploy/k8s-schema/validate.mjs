// Validates every document of Kubernetes manifests against the Kubernetes API's JSON schema
// (kubernetes-models, generated from Kubernetes' OpenAPI definitions), for the kinds that
// `podman kube play` cannot run (tests/deploy/container_test.sh runs the others too).
//   Usage: node validate.mjs MANIFEST.yaml...
// Prints one line a document; exits 1 if any fails or has a kind it does not know.
import { readFileSync } from "node:fs";
import { parseAllDocuments } from "yaml";

// apiVersion "group/version" (or "version" for the core group) -> the package's module path.
function modulePath(apiVersion) {
  const [group, version] = apiVersion.includes("/") ? apiVersion.split("/") : ["", apiVersion];
  return group === "" ? `kubernetes-models/${version}` : `kubernetes-models/${group}/${version}`;
}

let failed = false;
for (const file of process.argv.slice(2)) {
  for (const doc of parseAllDocuments(readFileSync(file, "utf8"))) {
    if (doc.errors.length > 0) {
      console.log(`${file}: not YAML: ${doc.errors[0].message}`);
      failed = true;
      continue;
    }
    const manifest = doc.toJS();
    if (manifest === null) continue;
    const where = `${file}: ${manifest.kind} ${manifest.metadata?.name ?? "(no name)"}`;
    let Model;
    try {
      Model = (await import(modulePath(String(manifest.apiVersion))))[manifest.kind];
    } catch {
      Model = undefined;
    }
    if (Model === undefined) {
      console.log(`${where}: no schema for ${manifest.apiVersion} ${manifest.kind}`);
      failed = true;
      continue;
    }
    try {
      new Model(manifest).validate();
      console.log(`${where}: valid`);
    } catch (error) {
      console.log(`${where}: ${error.message}`);
      failed = true;
    }
  }
}
process.exit(failed ? 1 : 0);
