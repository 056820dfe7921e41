// Validate glTF files with the Khronos glTF validator; prints one JSON report summary per file.
// Usage: node validate_gltf.mjs FILE.glb [...]
import { readFile } from "node:fs/promises";
import validator from "gltf-validator";

for (const path of process.argv.slice(2)) {
  const data = new Uint8Array(await readFile(path));
  const report = await validator.validateBytes(data, { maxIssues: 200 });
  const messages = report.issues.messages
    .filter((m) => m.severity <= 1)
    .map((m) => ({ code: m.code, severity: m.severity, message: m.message, pointer: m.pointer }));
  console.log(JSON.stringify({ path, errors: report.issues.numErrors, warnings: report.issues.numWarnings,
                               infos: report.issues.numInfos, info: report.info, messages }));
}
