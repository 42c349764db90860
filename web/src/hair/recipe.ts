// A recipe: everything that decides a generated hairstyle (docs/generation.md "Recipes"), the
// same fields, ranges and messages as training/tress/runtime/generate.py `Recipe` (the messages
// compared on tests/vectors/errors.json), so a recipe file moves between `tress generate` and the
// browser either way. Also its share-link form, the URL hash, which must carry the numbers exactly
// so a link regenerates the same strands.
import constants from '../constants.json';
import { MAX_SEED } from './sampler';
import { ANY, PRIOR } from './styles';

// Python's values (constants.json, written by python -m tress_export.page_constants).
const RECIPE = constants.recipe;
export const RECIPE_FORMAT = RECIPE.format;
export const RECIPE_VERSION = RECIPE.version; // 2: style (a version 1 recipe drew z from N(0, I): style "prior")
export const MAX_STRANDS = RECIPE.max_strands; // 100 points each: 400 MB of float32 output
export const MIN_GUIDES = RECIPE.min_guides;
export const MAX_GUIDES = RECIPE.max_guides;
export const MAX_CURLINESS = RECIPE.max_curliness;
export const MAX_TEMPERATURE = RECIPE.max_temperature;
/** Hex digits of the model id a share link carries: enough to tell packages apart, short to paste. */
export const LINK_MODEL_DIGITS = 16;

/** Field names as in Python and in the JSON file, so neither side needs a mapping. */
export interface Recipe {
  readonly seed: number; // hairstyle: latent, guide roots, dense roots
  readonly strands: number;
  readonly curliness: number; // scales the curl coefficients; 0 gives the low-pass hair
  readonly curl_seed: number; // the curl latent
  readonly temperature: number; // z ~ N(0, T^2 I)
  readonly guides: number;
  readonly style: string; // a style of the package's style prior, "any" of them, or "prior": N(0, I)
  readonly model_id: string; // the package it was made with ("" = whatever is installed)
}

export const DEFAULT_RECIPE: Recipe = Object.freeze({
  seed: 0, strands: 10_000, curliness: 1.0, curl_seed: 0, temperature: 1.0, guides: 512, style: ANY, model_id: '',
});

const FIELDS = Object.keys(DEFAULT_RECIPE) as (keyof Recipe)[];

/** A style name in recipes and links (style_prior.NAME). */
const STYLE_NAME = new RegExp(RECIPE.style_name);

/** A recipe that cannot be run: malformed or out of range. */
export class RecipeError extends Error {
  override name = 'RecipeError';
}

/**
 * A checked, frozen recipe: the defaults overridden by `fields`.
 *
 * @param maxStrands a lower cap than MAX_STRANDS for recipes from untrusted places (links).
 */
export function makeRecipe(fields: Partial<Recipe> = {}, maxStrands: number = MAX_STRANDS): Recipe {
  checkInt('maxStrands', maxStrands, 1, MAX_STRANDS);
  // Only the recipe's own fields: an object that has more (a Generation, a form's state) must not
  // carry them into a frozen recipe.
  const r = { ...DEFAULT_RECIPE };
  for (const k of FIELDS) if (k in fields) (r as Record<string, unknown>)[k] = fields[k];
  checkInt('seed', r.seed, 0, MAX_SEED);
  checkInt('curl_seed', r.curl_seed, 0, MAX_SEED);
  checkInt('strands', r.strands, 1, maxStrands);
  checkInt('guides', r.guides, MIN_GUIDES, MAX_GUIDES);
  checkFloat('curliness', r.curliness, MAX_CURLINESS);
  checkFloat('temperature', r.temperature, MAX_TEMPERATURE);
  if (typeof r.style !== 'string' || !STYLE_NAME.test(r.style)) {
    throw new RecipeError(`style must be a style name (lowercase letters, digits and _, at most 32), got ${show(r.style)}`);
  }
  if (typeof r.model_id !== 'string') throw new RecipeError(`model_id must be a string, got ${show(r.model_id)}`);
  return Object.freeze(r);
}

/** A recipe from its parsed JSON file: format, version and every field checked; unknown fields refused. */
/**
 * Whether two recipes give the same hairstyle but for its curls (curl seed, curliness): the same
 * guides, roots and low band, so one is the other with its curls redrawn or rescaled.
 */
export function sameHairstyle(a: Recipe, b: Recipe): boolean {
  return a.seed === b.seed && a.strands === b.strands && a.temperature === b.temperature && a.guides === b.guides
    && a.style === b.style;
}

export function recipeFromJson(data: unknown, maxStrands: number = MAX_STRANDS): Recipe {
  if (!isObject(data) || data.format !== RECIPE_FORMAT) {
    throw new RecipeError(`Not a Tress recipe (expected a JSON object with "format": "${RECIPE_FORMAT}")`);
  }
  const version = data.version ?? null; // missing: null, as Python's data.get gives None
  if (version !== 1 && version !== RECIPE_VERSION) {
    throw new RecipeError(`Recipe version ${show(version)}; this Tress reads versions 1 and ${RECIPE_VERSION}`);
  }
  // Version 1 had no style: its recipes drew z from N(0, I), which is style "prior" now.
  const known = version === 1 ? FIELDS.filter((k) => k !== 'style') : FIELDS;
  const unknown = Object.keys(data).filter((k) => !(known as string[]).includes(k) && k !== 'format' && k !== 'version');
  if (unknown.length > 0) throw new RecipeError(`Unknown recipe fields: ${clipped(unknown.sort().join(', '))}`);
  return makeRecipe({ ...(version === 1 ? { style: PRIOR } : {}), ...(data as Partial<Recipe>) }, maxStrands);
}

/** The recipe file's JSON object, in Python's field order. */
export function recipeToJson(r: Recipe): Record<string, unknown> {
  return {
    format: RECIPE_FORMAT, version: RECIPE_VERSION, seed: r.seed, strands: r.strands,
    curliness: r.curliness, curl_seed: r.curl_seed, temperature: r.temperature, guides: r.guides,
    style: r.style, model_id: r.model_id,
  };
}

// ---------------------------------------------------------------------- share links
const LINK_NUMBERS = ['seed', 'strands', 'curliness', 'curl_seed', 'temperature', 'guides'] as const;
const LINK_INTEGERS = new Set<string>(['seed', 'strands', 'curl_seed', 'guides']);
const INTEGER = /^\d+$/;
const DECIMAL = /^\d+(?:\.\d+)?(?:e[+-]?\d+)?$/; // what String(number) gives for 0..4
const MODEL = new RegExp(`^[0-9a-f]{${LINK_MODEL_DIGITS},64}$`); // a hand-made link may give the whole id
const HEX_ID = new RegExp(`^[0-9a-f]{${LINK_MODEL_DIGITS},}$`);

/**
 * The recipe as a URL hash,
 * `#seed=3&strands=10000&curliness=1&curl_seed=0&temperature=1&guides=512&style=any&model=<16 hex>`.
 * Numbers are written as String(number), the shortest text that reads back as the same double,
 * so a link round-trips bit for bit; `model` is left out for a recipe without a model id.
 */
export function recipeToHash(r: Recipe): string {
  const checked = makeRecipe(r);
  const parts = LINK_NUMBERS.map((k) => `${k}=${String(checked[k])}`);
  parts.push(`style=${checked.style}`);
  if (checked.model_id !== '') {
    if (!HEX_ID.test(checked.model_id)) {
      throw new RecipeError(`model_id must be "" or a hex model id to go in a link, got ${show(checked.model_id)}`);
    }
    parts.push(`model=${checked.model_id.slice(0, LINK_MODEL_DIGITS)}`);
  }
  return `#${parts.join('&')}`;
}

/**
 * A recipe from a share link's hash (with or without the leading '#'). Every number field must be
 * there (a link cut short must not silently fall back to defaults); `model`, if given, becomes
 * the recipe's model_id: a prefix of the package id (LINK_MODEL_DIGITS hex digits in the links
 * recipeToHash writes). A link without `style` is older than style priors and was made with
 * N(0, I): it reads as style "prior".
 *
 * @param maxStrands the cap on `strands` for links from elsewhere (the app passes 200,000).
 */
export function recipeFromHash(hash: string, maxStrands: number = MAX_STRANDS): Recipe {
  const text = hash.startsWith('#') ? hash.slice(1) : hash;
  if (text === '') throw new RecipeError('The link has no recipe (empty hash)');
  const values = new Map<string, string>();
  for (const part of text.split('&')) {
    const eq = part.indexOf('=');
    if (eq < 0) throw new RecipeError(`Malformed link field ${show(part)}: expected name=value`);
    const key = part.slice(0, eq);
    if (values.has(key)) throw new RecipeError(`The link gives ${key} twice`);
    values.set(key, part.slice(eq + 1));
  }
  const unknown = [...values.keys()].filter((k) => !(LINK_NUMBERS as readonly string[]).includes(k) && k !== 'style' && k !== 'model');
  if (unknown.length > 0) throw new RecipeError(`Unknown link fields: ${clipped(unknown.sort().join(', '))}`);
  const fields: Record<string, unknown> = {};
  for (const key of LINK_NUMBERS) {
    const value = values.get(key);
    if (value === undefined) throw new RecipeError(`The link has no ${key}`);
    if (!(LINK_INTEGERS.has(key) ? INTEGER : DECIMAL).test(value)) {
      const kind = LINK_INTEGERS.has(key) ? 'an integer' : 'a number';
      throw new RecipeError(`${key} must be ${kind} in the link, got ${show(value)}`);
    }
    fields[key] = Number(value);
  }
  const model = values.get('model');
  if (model !== undefined && !MODEL.test(model)) {
    throw new RecipeError(`model must be ${LINK_MODEL_DIGITS} to 64 lowercase hex digits in the link, got ${show(model)}`);
  }
  fields.model_id = model ?? '';
  // makeRecipe checks the name, so a link and a file refuse the same styles.
  fields.style = values.get('style') ?? PRIOR;
  return makeRecipe(fields as Partial<Recipe>, maxStrands);
}

// ---------------------------------------------------------------------- checks
function checkInt(name: string, value: unknown, lo: number, hi: number): void {
  if (typeof value !== 'number' || !Number.isInteger(value) || value < lo || value > hi) {
    throw new RecipeError(`${name} must be an integer in ${lo}..${hi.toLocaleString('en-US')}, got ${show(value)}`);
  }
}

function checkFloat(name: string, value: unknown, hi: number): void {
  if (typeof value !== 'number' || !Number.isFinite(value) || !(value >= 0 && value <= hi)) {
    throw new RecipeError(`${name} must be a number in 0..${hi}, got ${show(value)}`);
  }
}

function isObject(value: unknown): value is Record<string, unknown> {
  return typeof value === 'object' && value !== null && !Array.isArray(value);
}

/** A bad value as JSON, as a recipe file holds it; numbers by String, which writes NaN and Infinity. */
function show(value: unknown): string {
  return clipped(typeof value === 'number' || value === undefined ? String(value) : JSON.stringify(value) ?? String(value));
}

/** What an error message quotes of a value: a pasted link or file can hold megabytes. */
const QUOTED_CHARS = 60;

function clipped(text: string): string {
  return text.length <= QUOTED_CHARS ? text : `${text.slice(0, QUOTED_CHARS)}… (${text.length.toLocaleString('en-US')} characters)`;
}
