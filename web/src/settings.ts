// The page's limits, in one place. The model's own numbers (points a strand, latent sizes, the skin
// clearance) are not here: they come from the package manifest, written by Python.

/** The most strands a link or a recipe file may ask of the page (docs/generation.md). */
export const PAGE_MAX_STRANDS = 200_000;

/** The strand slider's range; a typed count or a link may go up to PAGE_MAX_STRANDS. */
export const SLIDER_MIN_STRANDS = 1_000;
export const SLIDER_MAX_STRANDS = 100_000;

/** The largest file the page opens; sizes are checked before a byte is read. */
export const MAX_FILE_BYTES = 200 * 1024 * 1024;

/** Strands per densify / curl_curves run: bounds densify's (N, G) neighbour search's memory. */
export const CHUNK = 16_384;

/** The most onnxruntime-web threads, and strand lanes, the generation worker uses. */
export const MAX_THREADS = 4;
