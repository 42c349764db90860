// Recipe files the page refuses: the messages Python's Recipe.from_json gives for the same JSON
// (tests/vectors/errors.json, tress_export.error_vectors), and the page's own checks. Recipes that
// read, and share links, are in generate.test.ts.
import { describe, expect, it } from 'vitest';
import { makeRecipe, RecipeError, recipeFromJson } from '../../web/src/hair/recipe';
import { readVectors } from './vectors';

/** What `run` throws; undefined when it returns. */
function thrown(run: () => unknown): unknown {
  try {
    run();
  } catch (error) {
    return error;
  }
  return undefined;
}

describe('malformed recipes', () => {
  it('are refused with the messages Python gives (tests/vectors/errors.json)', () => {
    const { recipes } = readVectors<{ recipes: { recipe: unknown; message: string }[] }>('errors.json');
    for (const { recipe, message } of recipes) {
      const error = thrown(() => recipeFromJson(recipe));
      expect(error, message).toBeInstanceOf(RecipeError);
      expect((error as RecipeError).message).toBe(message);
    }
  });

  it('from untrusted places are capped, and NaN (no JSON value) is refused', () => {
    const base = { format: 'tress-recipe', version: 2 };
    expect(() => recipeFromJson({ ...base, strands: 300_000 }, 200_000)).toThrow('strands must be an integer in 1..200,000');
    expect(() => makeRecipe({ curliness: Number.NaN })).toThrow(new RecipeError('curliness must be a number in 0..4, got NaN'));
  });
});
