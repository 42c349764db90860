// The lil-gui panel: the recipe's fields, the example hairstyles, the hair colour, the view mode,
// camera views, files, the share link and the backend. Every controller carries its line of helpText.ts as a
// tooltip.
// It keeps its own copy of the settings and says which kind of change happened; the page decides
// what to run.
import GUI, { type Controller } from 'lil-gui';
import { makeRecipe, MAX_GUIDES, MIN_GUIDES, type Recipe } from '../hair/recipe';
import { ANY, PRIOR } from '../hair/styles';
import type { CameraView } from '../render/Viewer';
import { SLIDER_MAX_STRANDS, SLIDER_MIN_STRANDS } from '../settings';
import type { BackendChoice } from '../worker/messages';
import { CAMERA_KEYS } from './cameraKeys';
import { EXAMPLES, exampleFields } from './examples';
import { CONTROL_HELP, type HelpKey } from './helpText';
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
  /** A camera button: the viewer moves the camera (keys and double-click do the same). */
  camera(view: CameraView): void;
  save(format: string): void;
  saveRecipe(): void;
  open(): void;
  /** Copies the share link; resolves to whether it was copied (the page reports a failure). */
  copyLink(): Promise<boolean>;
  /** Another backend was chosen. */
  backend(): void;
}

/** Where style.css lays the panel over the view instead of beside it. */
const NARROW_SCREEN = '(max-width: 700px)';
/** How long "copy share link" reads "copied ✓" after a copy. */
const COPIED_MS = 2_000;
const COPY_LABEL = 'copy share link';
const CAMERA_BUTTONS: readonly [CameraView, string][] = [
  ['reset', 'reset view'], ['front', 'front'], ['side', 'side'], ['back', 'back'], ['frame', 'frame hair'],
];

export class ControlPanel {
  readonly settings: PanelSettings;
  private readonly gui: GUI;
  private readonly density: { log10: number };
  private readonly densityController: Controller;
  private readonly styleController: Controller;
  /** Where folders of other parts of the page go (addFolder). */
  private readonly curls: GUI;
  private copiedTimer: ReturnType<typeof setTimeout> | undefined;

  /**
   * @param container the element the panel fills.
   * @param formats the hairstyle formats offered under "save".
   * @param maxStrands the most strands the page runs (makeRecipe's cap for the panel's recipe).
   */
  constructor(container: HTMLElement, settings: PanelSettings, formats: readonly string[], actions: PanelActions,
    private readonly maxStrands: number) {
    this.settings = settings;
    this.gui = new GUI({ container, title: 'controls', width: container.clientWidth });
    // A narrow screen (style.css lays the panel over the view below the same width) starts with
    // the view whole and the panel's title bar alone, which opens it.
    if (window.matchMedia(NARROW_SCREEN).matches) this.gui.close();
    const s = this.settings;

    const hairstyle = this.gui.addFolder('hairstyle');
    // Density spans two decades, so the slider moves in log10(strands).
    this.density = { log10: Math.log10(s.strands) };
    this.densityController = hairstyle.add(this.density, 'log10', Math.log10(SLIDER_MIN_STRANDS), Math.log10(SLIDER_MAX_STRANDS), 0.01)
      .onChange(() => {
        s.strands = strandsAt(this.density.log10);
        this.nameDensity();
        strandCount.updateDisplay();
      })
      .onFinishChange(() => actions.generate());
    // Its number box would show log10; the label carries the count instead (style.css hides the box).
    this.densityController.domElement.classList.add('log-slider');
    tip(this.densityController, 'strands');
    // The slider cannot hit an exact count nor go past 100,000: a field takes one typed. No min or
    // max here, so an out-of-range count reaches makeRecipe and its message, as a link's would.
    const strandCount = tip(hairstyle.add(s, 'strands').step(1).name('strand count'), 'strands')
      .onFinishChange(() => {
        this.density.log10 = Math.log10(Math.min(Math.max(s.strands, SLIDER_MIN_STRANDS), SLIDER_MAX_STRANDS));
        this.refresh();
        actions.generate();
      });
    this.nameDensity();
    // The package's names arrive with the models (setStyles); until then the linked style stands alone.
    this.styleController = tip(hairstyle.add(s, 'style', styleOptions([s.style].filter((name) => name !== ANY && name !== PRIOR)))
      .onChange(() => actions.generate()), 'style');
    // Seeds get number fields, not sliders: 2^32 values do not fit a slider; makeRecipe checks the range.
    tip(hairstyle.add(s, 'seed').min(0).step(1).name('hairstyle seed').onFinishChange(() => actions.generate()), 'seed');
    this.addReroll(hairstyle, 'seed', 'new hairstyle', actions);
    tip(hairstyle.add(s, 'temperature', 0, 2, 0.01).onFinishChange(() => actions.generate()), 'temperature');
    tip(hairstyle.add(s, 'guides', MIN_GUIDES, MAX_GUIDES, 1).name('guide count').onFinishChange(() => actions.generate()), 'guides');

    const curls = this.gui.addFolder('curls');
    this.curls = curls;
    tip(curls.add(s, 'curliness', 0, 2, 0.01).onChange(() => actions.recompose()), 'curliness');
    tip(curls.add(s, 'curl_seed').min(0).step(1).name('curl seed').onFinishChange(() => actions.generate()), 'curl_seed');
    this.addReroll(curls, 'curl_seed', 're-roll curls', actions);

    // Two buttons a row (style.css), so eight styles take four rows of the panel.
    const examples = this.gui.addFolder('examples');
    examples.domElement.classList.add('examples');
    for (const example of EXAMPLES) {
      tip(examples.add({ load: () => {
        // The example's fields replace the panel's, then it generates as any change does, so the
        // page checks the recipe (a typed strand count may be out of range) and the link follows.
        Object.assign(s, exampleFields(example));
        this.refresh();
        actions.generate();
      } }, 'load').name(example.label), 'examples');
    }

    const look = this.gui.addFolder('view');
    tip(look.addColor(s, 'colour').name('hair colour').onChange(() => actions.colour()), 'colour');
    tip(look.add(s, 'view', [...VIEW_MODES]).name('show').onChange(() => actions.view()), 'view');

    // Each button names its key (ui/cameraKeys.ts); framing is the viewer's double-click.
    const camera = this.gui.addFolder('camera');
    camera.domElement.classList.add('camera');
    for (const [view, label] of CAMERA_BUTTONS) {
      const key = Object.keys(CAMERA_KEYS).find((k) => CAMERA_KEYS[k] === view);
      const name = `${label} (${key === undefined ? 'double-click' : key.toUpperCase()})`;
      tip(camera.add({ move: () => actions.camera(view) }, 'move').name(name), 'camera');
    }

    const files = this.gui.addFolder('files');
    const savers: Record<string, () => void> = {};
    for (const format of formats) savers[format] = () => actions.save(format);
    for (const format of formats) tip(files.add(savers, format).name(`save ${format}`), 'files');
    tip(files.add({ saveRecipe: () => actions.saveRecipe() }, 'saveRecipe').name('save recipe .json'), 'files');
    tip(files.add({ open: () => actions.open() }, 'open').name('open file… (or drop it)'), 'files');
    const copy: Controller = tip(files.add({ copyLink: () => void actions.copyLink().then((copied) => {
      if (copied) this.confirmCopy(copy);
    }) }, 'copyLink').name(COPY_LABEL), 'files');

    const engine = this.gui.addFolder('engine');
    tip(engine.add(s, 'backend', ['auto', 'wasm', 'webgpu']).onChange(() => actions.backend()), 'backend');
  }

  /** A folder for another part of the page (the edits, EditFolder.ts), after the curls. */
  addFolder(title: string): GUI {
    const folder = this.gui.addFolder(title);
    this.curls.domElement.after(folder.domElement);
    return folder;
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
    return makeRecipe({ seed, curl_seed, strands, curliness, temperature, guides, style, model_id: '' }, this.maxStrands);
  }

  dispose(): void {
    clearTimeout(this.copiedTimer);
    this.gui.destroy();
  }

  /** The copy button says it copied for a while: a clipboard write shows nothing by itself. */
  private confirmCopy(button: Controller): void {
    clearTimeout(this.copiedTimer);
    button.name('copied ✓');
    this.copiedTimer = setTimeout(() => button.name(COPY_LABEL), COPIED_MS);
  }

  /** A button that draws a new random `key` seed and generates. */
  private addReroll(folder: GUI, key: 'seed' | 'curl_seed', name: string, actions: PanelActions): void {
    tip(folder.add({ roll: () => {
      this.settings[key] = randomSeed();
      this.refresh();
      actions.generate();
    } }, 'roll').name(name), key);
  }

  private refresh(): void {
    this.nameDensity();
    for (const controller of this.gui.controllersRecursive()) controller.updateDisplay();
  }

  private nameDensity(): void {
    this.densityController.name(`strands ${this.settings.strands.toLocaleString('en-US')}`);
  }
}

/** Gives the controller its tooltip (the help panel's line for `key`) and returns it, for chaining. */
function tip(controller: Controller, key: HelpKey): Controller {
  controller.domElement.title = CONTROL_HELP[key];
  return controller;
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
