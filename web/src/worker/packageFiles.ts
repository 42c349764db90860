// Downloading the model package's files and checking them against manifest.json, as
// tress.runtime.package does in Python: for the generation worker (worker.ts) and for the page, which
// fetches the head mesh itself so that the head is drawn while the worker loads the models.
import type { Manifest } from './pipeline';

export function declaredSize(manifest: Manifest, file: string): number {
  const entry = manifest.files[file];
  if (entry === undefined) throw new Error(`manifest.json lists no size and checksum for ${file}`);
  return entry.bytes;
}

export async function fetchOk(url: URL): Promise<Response> {
  // no-cache revalidates: a replaced package must not mix with files cached from the old one.
  const response = await fetch(url, { cache: 'no-cache' });
  if (!response.ok) throw new Error(`Could not download ${url.pathname}: HTTP ${response.status} ${response.statusText}`);
  return response;
}

/** The file's bytes, reporting each chunk's size as it arrives. */
export async function download(url: URL, onBytes: (bytes: number) => void = () => {}): Promise<Uint8Array<ArrayBuffer>> {
  const response = await fetchOk(url);
  if (response.body === null) throw new Error(`Could not download ${url.pathname}: the response has no body`);
  const reader = response.body.getReader();
  const chunks: Uint8Array[] = [];
  let size = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    chunks.push(value);
    size += value.byteLength;
    onBytes(value.byteLength);
  }
  const bytes = new Uint8Array(size);
  let at = 0;
  for (const chunk of chunks) {
    bytes.set(chunk, at);
    at += chunk.byteLength;
  }
  return bytes;
}

/** The file's size and sha256 against the manifest. */
export async function verify(manifest: Manifest, file: string, bytes: Uint8Array<ArrayBuffer>): Promise<void> {
  const expected = declaredSize(manifest, file);
  if (bytes.byteLength !== expected) {
    throw new Error(`${file} has ${bytes.byteLength} bytes but manifest.json says ${expected}: the model package is incomplete or mixed`);
  }
  // Web Crypto exists only in secure contexts (https, localhost); elsewhere the size check stands alone.
  if (crypto.subtle === undefined) return;
  const digest = new Uint8Array(await crypto.subtle.digest('SHA-256', bytes));
  const hex = Array.from(digest, (b) => b.toString(16).padStart(2, '0')).join('');
  if (hex !== manifest.files[file].sha256) {
    throw new Error(`${file} does not match its sha256 in manifest.json: the model package is corrupt or mixed`);
  }
}
