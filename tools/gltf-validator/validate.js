// Runs the Khronos glTF validator on one .glb or .gltf file and prints its report (JSON) on
// stdout: issues.numErrors, numWarnings and every message. Exit code 0 when the report was made
// (whatever it says), 2 when it could not be. Installed beside its node_modules by tools/env.sh.
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

const file = process.argv[2];
if (!file) {
    console.error('usage: node validate.js FILE.glb|FILE.gltf');
    process.exit(2);
}
const bytes = new Uint8Array(fs.readFileSync(file));
validator
    .validateBytes(bytes, {
        uri: path.basename(file),
        maxIssues: 0,
        // A .gltf may name sidecar files: read them from beside it.
        externalResourceFunction: (uri) =>
            new Promise((resolve, reject) => {
                fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)), (error, data) =>
                    error ? reject(error.toString()) : resolve(new Uint8Array(data)));
            }),
    })
    .then((report) => {
        process.stdout.write(JSON.stringify(report, null, 1) + '\n');
    })
    .catch((error) => {
        console.error(`${file}: the validator failed: ${error}`);
        process.exit(2);
    });
