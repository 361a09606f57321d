// Validates a .glb with the Khronos glTF validator (npm: gltf-validator) and prints its report as JSON.
// Usage: NODE_PATH=.ci/node/node_modules node tests/data/gltf-validate.js FILE.glb
const validator = require('gltf-validator');
const fs = require('fs');
const bytes = new Uint8Array(fs.readFileSync(process.argv[2]));
validator
  .validateBytes(bytes, { maxIssues: 100 })
  .then((report) => {
    process.stdout.write(JSON.stringify(report, null, 1));
  })
  .catch((e) => {
    console.error('gltf-validator failed: ' + e);
    process.exit(1);
  });
