// Runs one view test (ctest's entry point). It fails, saying what is missing, when the npm packages are not
// installed (`npm ci` in tests/view, which ./run.sh does) or, for the browser test, when chromium is missing: a
// test that cannot run is a failure, never a skip.
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";

const here = path.dirname(fileURLToPath(import.meta.url));
const [test, ...rest] = process.argv.slice(2);
if (!fs.existsSync(path.join(here, "node_modules", "puppeteer-core")) ||
    !fs.existsSync(path.join(here, "node_modules", "@foxglove", "ws-protocol"))) {
  console.log(`FAILED: no node_modules in ${here} (run \`npm ci\` there; ./run.sh does)`);
  process.exit(1);
}
const chromium = process.env.CHROMIUM || "/usr/bin/chromium";
if (["live.test.mjs", "sil.test.mjs", "events.test.mjs", "camera.test.mjs"].includes(test) && !fs.existsSync(chromium)) {
  console.log(`FAILED: no browser at ${chromium} (Debian package chromium; ./run.sh installs it)`);
  process.exit(1);
}
process.argv = [process.argv[0], path.join(here, test), ...rest];
await import(pathToFileURL(path.join(here, test)).href);
