// onnxruntime-web (WASM backend, in Node) runs the shipped graphs as onnxruntime does in Python:
// every generation graph on the inputs of tests/vectors/onnx.json within its tolerance.
import { readFileSync } from 'node:fs';
import * as ort from 'onnxruntime-web';
import { describe, expect, it } from 'vitest';
import { decode, maxAbsDiff, readVectors, ROOT, type Encoded } from './vectors';

interface Golden {
  model_id: string;
  tolerance: number;
  graphs: Record<string, { inputs: Record<string, Encoded>; outputs: Record<string, Encoded> }>;
}

const MODELS = `${ROOT}web/public/models/`;
const golden = readVectors<Golden>('onnx.json');
const manifest = JSON.parse(readFileSync(`${MODELS}manifest.json`, 'utf8'));

ort.env.wasm.numThreads = 1;

describe('shipped ONNX graphs on onnxruntime-web (wasm)', () => {
  it('the vectors were written for the shipped models', () => {
    expect(golden.model_id).toBe(manifest.model_id);
  });

  for (const [name, graph] of Object.entries(golden.graphs)) {
    it(`${name} matches onnxruntime (Python) within ${golden.tolerance}`, async () => {
      const bytes = readFileSync(`${MODELS}${manifest.graphs[name].file}`);
      const session = await ort.InferenceSession.create(new Uint8Array(bytes), {
        executionProviders: ['wasm'],
      });
      const feeds: Record<string, ort.Tensor> = {};
      for (const [input, entry] of Object.entries(graph.inputs)) {
        feeds[input] = new ort.Tensor('float32', decode(entry) as Float32Array, entry.shape);
      }
      const outputs = await session.run(feeds);
      for (const [output, entry] of Object.entries(graph.outputs)) {
        expect(outputs[output].dims).toEqual(entry.shape);
        const error = maxAbsDiff(outputs[output].data as Float32Array, decode(entry));
        expect(error, `${name}.${output}`).toBeLessThanOrEqual(golden.tolerance);
      }
      await session.release();
    });
  }
});
