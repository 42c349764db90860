// The lil-gui panel: the recipe's fields, the hair colour, the view mode, files, the share link and
// the backend.
// It keeps its own copy of the settings and says which kind of change happened; the page decides
// what to run.
import GUI, { type Controller } from 'lil-gui';
import { makeRecipe, MAX_GUIDES, MIN_GUIDES, type Recipe } from '../hair/recipe';
import { ANY, PRIOR } from '../hair/styles';
import type { BackendChoice } from '../worker/messages';
import { VIEW_MODES, type ViewMode } from './viewModes';

export interface PanelSettings {
  seed: number;
  curl_seed: number;
  strands: number;
  curliness: number;
  temperature: number;
  guides: number;
  /** The style prior's style, 'any' or 'prior' (recipe.style). */
  style: string;
  colour: string;
  view: ViewMode;
  /** The backend asked for (the page's ?backend=, 'auto' without one). */
  backend: BackendChoice;
}

export interface PanelActions {
  /** A field that changes the hairstyle changed (or a seed was re-rolled). */
  generate(): void;
  /** Only the curliness changed. */
  recompose(): void;
  colour(): void;
  view(): void;
  save(format: string): void;
  saveRecipe(): void;
  open(): void;
  copyLink(): void;
  /** Another backend was chosen. */
  backend(): void;
}

const MIN_STRANDS = 1_000;
const MAX_STRANDS = 100_000;

export class ControlPanel {
  readonly settings: PanelSettings;
  private readonly gui: GUI;
  private readonly density: { log10: number };
  private readonly densityController: Controller;
  private readonly styleController: Controller;

  /**
   * @param container the element the panel fills.
   * @param formats the hairstyle formats offered under "save".
   */
  constructor(container: HTMLElement, settings: PanelSettings, formats: readonly string[], actions: PanelActions) {
    this.settings = settings;
    this.gui = new GUI({ container, title: 'Tress', width: container.clientWidth });
    const s = this.settings;

    const hairstyle = this.gui.addFolder('hairstyle');
    // Density spans two decades, so the slider moves in log10(strands).
    this.density = { log10: Math.log10(s.strands) };
    this.densityController = hairstyle.add(this.density, 'log10', Math.log10(MIN_STRANDS), Math.log10(MAX_STRANDS), 0.01)
      .onChange(() => {
        s.strands = strandsAt(this.density.log10);
        this.nameDensity();
      })
      .onFinishChange(() => actions.generate());
    // Its number box would show log10; the label carries the count instead (style.css hides the box).
    this.densityController.domElement.classList.add('log-slider');
    this.nameDensity();
    // The package's names arrive with the models (setStyles); until then the linked style stands alone.
    this.styleController = hairstyle.add(s, 'style', styleOptions([s.style].filter((name) => name !== ANY && name !== PRIOR)))
      .onChange(() => actions.generate());
    // Seeds get number fields, not sliders: 2^32 values do not fit a slider; makeRecipe checks the range.
    hairstyle.add(s, 'seed').min(0).step(1).name('hairstyle seed').onFinishChange(() => actions.generate());
    this.addReroll(hairstyle, 'seed', 'new hairstyle', actions);
    hairstyle.add(s, 'temperature', 0, 2, 0.01).onFinishChange(() => actions.generate());
    hairstyle.add(s, 'guides', MIN_GUIDES, MAX_GUIDES, 1).name('guide count').onFinishChange(() => actions.generate());

    const curls = this.gui.addFolder('curls');
    curls.add(s, 'curliness', 0, 2, 0.01).onChange(() => actions.recompose());
    curls.add(s, 'curl_seed').min(0).step(1).name('curl seed').onFinishChange(() => actions.generate());
    this.addReroll(curls, 'curl_seed', 're-roll curls', actions);

    const look = this.gui.addFolder('view');
    look.addColor(s, 'colour').name('hair colour').onChange(() => actions.colour());
    look.add(s, 'view', [...VIEW_MODES]).name('show').onChange(() => actions.view());

    const files = this.gui.addFolder('files');
    const savers: Record<string, () => void> = {};
    for (const format of formats) savers[format] = () => actions.save(format);
    for (const format of formats) files.add(savers, format).name(`save ${format}`);
    files.add({ saveRecipe: () => actions.saveRecipe() }, 'saveRecipe').name('save recipe .json');
    files.add({ open: () => actions.open() }, 'open').name('open file… (or drop it)');
    files.add({ copyLink: () => actions.copyLink() }, 'copyLink').name('copy share link');

    const engine = this.gui.addFolder('engine');
    engine.add(s, 'backend', ['auto', 'wasm', 'webgpu']).onChange(() => actions.backend());
  }

  /** Offers the package's styles (manifest order) between 'any' and 'prior'. */
  setStyles(names: readonly string[]): void {
    this.styleController.options(styleOptions(names));
  }

  /** Shows a recipe from elsewhere (a link, a file) in the fields. */
  show(recipe: Recipe): void {
    const s = this.settings;
    s.seed = recipe.seed;
    s.curl_seed = recipe.curl_seed;
    s.strands = recipe.strands;
    s.curliness = recipe.curliness;
    s.temperature = recipe.temperature;
    s.guides = recipe.guides;
    s.style = recipe.style;
    this.density.log10 = Math.log10(recipe.strands);
    this.refresh();
  }

  /** The recipe the fields describe, for whatever models are installed; throws RecipeError when out of range. */
  recipe(): Recipe {
    const { seed, curl_seed, strands, curliness, temperature, guides, style } = this.settings;
    return makeRecipe({ seed, curl_seed, strands, curliness, temperature, guides, style, model_id: '' });
  }

  dispose(): void {
    this.gui.destroy();
  }

  /** A button that draws a new random `key` seed and generates. */
  private addReroll(folder: GUI, key: 'seed' | 'curl_seed', name: string, actions: PanelActions): void {
    folder.add({ roll: () => {
      this.settings[key] = randomSeed();
      this.refresh();
      actions.generate();
    } }, 'roll').name(name);
  }

  private refresh(): void {
    this.nameDensity();
    for (const controller of this.gui.controllersRecursive()) controller.updateDisplay();
  }

  private nameDensity(): void {
    this.densityController.name(`strands ${this.settings.strands.toLocaleString('en-US')}`);
  }
}

/** The style dropdown's labels and values: 'prior' says what it is, the paper's N(0, I). */
function styleOptions(names: readonly string[]): Record<string, string> {
  const options: Record<string, string> = { [ANY]: ANY };
  for (const name of names) options[name] = name;
  options['prior (N(0, I), paper)'] = PRIOR;
  return options;
}

/** 10^x to two significant digits, so the counts read round (1,100, not 1,122). */
function strandsAt(log10: number): number {
  return Number((10 ** log10).toPrecision(2));
}

function randomSeed(): number {
  return crypto.getRandomValues(new Uint32Array(1))[0];
}
