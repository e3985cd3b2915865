// Parses Mermaid diagrams with Mermaid's own parser. Reads diagrams from stdin, separated
// by lines `%% next diagram`; prints one line per diagram, its type or `error: ...`, and
// exits 1 if any failed. jsdom stands in for the browser Mermaid expects (its sanitiser
// needs a window).
import { readFileSync } from 'node:fs';
import { JSDOM } from 'jsdom';

const dom = new JSDOM('<!doctype html><html><body></body></html>');
globalThis.window = dom.window;
globalThis.document = dom.window.document;
const { default: mermaid } = await import('mermaid');

const diagrams = readFileSync(0, 'utf8').split('\n%% next diagram\n');
for (const text of diagrams) {
  try {
    const result = await mermaid.parse(text);
    console.log(result.diagramType);
  } catch (error) {
    console.log(`error: ${error.message.replaceAll('\n', ' ')}`);
    process.exitCode = 1;
  }
}
