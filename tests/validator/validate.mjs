// Validates glTF files with the Khronos glTF validator and prints one JSON line per file:
// {"file", "errors", "warnings", "infos", "messages": ["CODE pointer: message", ...]}.
// Exit status 0 when every file has no errors, 1 otherwise, 2 on bad usage.
import { readFileSync } from "node:fs";
import { basename } from "node:path";
import validator from "gltf-validator";

const files = process.argv.slice(2);
if (files.length === 0) {
    console.error("usage: node validate.mjs FILE.glb...");
    process.exit(2);
}
let failed = false;
for (const file of files) {
    const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), {
        uri: basename(file),
        maxIssues: 50,
    });
    const issues = report.issues;
    failed ||= issues.numErrors > 0;
    console.log(JSON.stringify({
        file,
        errors: issues.numErrors,
        warnings: issues.numWarnings,
        infos: issues.numInfos,
        messages: issues.messages.map((m) => `${m.code} ${m.pointer ?? ""}: ${m.message}`),
    }));
}
process.exit(failed ? 1 : 0);
