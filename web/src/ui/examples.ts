// The gallery of example hairstyles: one recipe per style of the style prior (manifest `styles`),
// each seed 0 with the default settings, so a first-time visitor sees what each style looks like
// in one click. The strand count stays the visitor's (it decides how long a generation takes).
import { DEFAULT_RECIPE, type Recipe } from '../hair/recipe';

export interface Example {
  /** The button's label. */
  readonly label: string;
  readonly style: string;
  readonly seed: number;
}

export const EXAMPLES: readonly Example[] = [
  { label: 'curly', style: 'curly', seed: 0 },
  { label: 'coily', style: 'coily', seed: 0 },
  { label: 'wavy', style: 'wavy', seed: 0 },
  { label: 'bob', style: 'bob', seed: 0 },
  { label: 'bangs', style: 'bangs', seed: 0 },
  { label: 'ponytail', style: 'ponytail', seed: 0 },
  { label: 'long straight', style: 'long_straight', seed: 0 },
  { label: 'buzz', style: 'buzz', seed: 0 },
];

/**
 * The recipe fields an example sets: its style and seed over the defaults, all but the strand
 * count (and model id), which stay the page's.
 */
export function exampleFields(example: Example): Omit<Recipe, 'strands' | 'model_id'> {
  const { curl_seed, curliness, temperature, guides } = DEFAULT_RECIPE;
  return { seed: example.seed, curl_seed, curliness, temperature, guides, style: example.style };
}
