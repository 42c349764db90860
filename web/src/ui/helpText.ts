// What each control of the panel does, in one line: the panel's tooltips and the help panel's list
// read the same texts, so the two never disagree. Facts from docs/generation.md ("The path") and
// docs/model.md ("Style priors", "Curls").

/** The help panel's entries, in the panel's order: a label and its line. */
export const CONTROL_HELP = {
  strands: 'How many dense strands to grow: the slider spans 1,000 to 100,000, the strand count field takes 1 to 200,000. More strands keep the first ones.',
  style: 'Which style prior z is drawn from: one of the training set\'s styles, "any" (a style at random) or "prior", the paper\'s N(0, I), whose draws mostly look medium straight.',
  seed: 'Seeds the guide latent z and the guide and dense roots: another seed is another hairstyle of the style. "new hairstyle" picks one at random.',
  temperature: 'Scales the latent draw (N(0, T² I), then moved and scaled to one of the style\'s two clusters): 0 gives the cluster\'s mean (z = 0 for "prior"), higher values vary more and look less plausible.',
  guides: 'How many guide strands the VAE decodes (8 to 4,096); each dense strand is densified from its 8 nearest guides.',
  curliness: 'Scales the curls, the high-frequency detail added to every strand: 0 leaves the smooth low-pass hair, 1 the model\'s curls. Roots never move.',
  curl_seed: 'Seeds the curls (their shape and each guide\'s phase): another seed changes only the curls. "re-roll curls" picks one at random.',
  densify: 'For opened guide curves (a groom\'s flagged guides, else every curve; 8 to 4,096): grows "dense strands" strands where the guides are, roots from "edit seed", curves blended from the guides\' own and curls at the edit curl seed; the guides are kept as given, flagged in a saved .usda.',
  recurl: 'Keeps every strand\'s root and smooth shape and draws new curls at "edit curl seed", times "edit curliness" (0: smooth); "curls of" takes them from the hairstyle\'s own encoding or from a style (curly, wavy, ...); "own curls" scales the hairstyle\'s own curls instead.',
  vary: 'A hairstyle near the one on screen: the model\'s encoding of it plus "variation temperature" x noise from "edit seed" (0: the model\'s reading of it), as many strands as it has.',
  colour: 'The colour the strands are drawn in; not part of the recipe.',
  camera: 'Move the camera: reset view (R) back to the start, front (F), side (S) or back (B) views of the head at the present distance; double-click the view to fit the hair in it. Drag to orbit, right-drag to pan, wheel to zoom.',
  view: 'What the view draws: the dense strands, the guides, both overlaid or side by side, or the learned densification against copying the nearest guide.',
  files: 'Save the hairstyle (.hair .data .obj .ply .usda) or its recipe .json, open or drop a hairstyle or recipe, or copy the share link that regenerates this hairstyle.',
  backend: 'Where the networks run: auto (WebGPU on a hardware GPU, else WASM), wasm or webgpu; changing it reloads the page.',
  examples: 'One click generates that style with hairstyle seed 0 and the default settings, keeping the strand count.',
} as const;

export type HelpKey = keyof typeof CONTROL_HELP;

/** The labels the help panel gives the entries: the panel's own names. */
export const HELP_LABELS: Record<HelpKey, string> = {
  strands: 'strands', style: 'style', seed: 'hairstyle seed', temperature: 'temperature', guides: 'guide count',
  curliness: 'curliness', curl_seed: 'curl seed', densify: 'densify guides', recurl: 're-curl', vary: 'variations', colour: 'hair colour', camera: 'camera', view: 'show', files: 'files',
  backend: 'backend', examples: 'examples',
};
