// The page: what is on screen, what was asked for, and the wiring between the panel, the
// generation worker, the viewer and files. Everything drawn comes from one place, `show*`, so
// the stats, the share link and the page state always describe what is on screen.
import type { Alignment } from './hair/align';
import { N_POINTS } from './hair/compose';
import { evenOffsets } from './hair/keepOut';
import { DEFAULT_RECIPE, recipeFromHash, recipeFromJson, recipeToHash, recipeToJson, sameHairstyle, type Recipe } from './hair/recipe';
import type { ClosestGuides } from './io/closestGuides';
import { FormatError } from './io/errors';
import { GUIDE_FORMATS, READ_FORMATS, WRITE_FORMATS } from './io/formats';
import { fromDense, pointCount, strandCount, type Hairstyle } from './io/hairstyle';
import { GuideLines } from './render/GuideLines';
import { HairMesh } from './render/HairMesh';
import { HeadMesh } from './render/HeadMesh';
import { Viewer } from './render/Viewer';
import { PAGE_MAX_STRANDS } from './settings';
import { CameraKeys } from './ui/cameraKeys';
import { ControlPanel } from './ui/ControlPanel';
import { EditFolder } from './ui/EditFolder';
import { ErrorBanner } from './ui/ErrorBanner';
import { FileIntake } from './ui/FileIntake';
import { HelpPanel } from './ui/HelpPanel';
import { publish } from './ui/pageState';
import { ProgressBar } from './ui/ProgressBar';
import { saveFile } from './ui/saveFile';
import { formatStats } from './ui/stats';
import { needsCopy, viewsOf } from './ui/viewModes';
import { AlignClient } from './worker/AlignClient';
import { FileClient } from './worker/FileClient';
import { GenerationClient } from './worker/GenerationClient';
import type { CurlsReply, Edit, Edited, EngineChoice, Ready, Result } from './worker/messages';

const DEFAULT_COLOUR = '#4e2f1f';
/** What the progress line says while each kind of request runs. */
const ACTIVITY = { generate: 'Generating', densify: 'Densifying', recurl: 'Re-curling', vary: 'Varying' } as const;

export interface AppElements {
  viewport: HTMLElement;
  panel: HTMLElement;
  stats: HTMLElement;
  progress: HTMLElement;
  error: HTMLElement;
  /** A line like the error's for what is not an error: a recipe run on other models. */
  notice: HTMLElement;
  /** The about/help panel and the header button that opens it. */
  help: HTMLElement;
  helpButton: HTMLButtonElement;
}

/** The hairstyle on screen. */
interface Shown {
  hairstyle: Hairstyle;
  /** Null for a hairstyle opened from a file. */
  recipe: Recipe | null;
  /** File names for saving it, without the extension. */
  name: string;
  hasCopy: boolean;
  /** What the stats line says first: '' for a generated hairstyle. */
  note: string;
  /** A generated hairstyle's guides (G * N_POINTS * 3), their root uv and the strands' closest
   * guides from the blend weights, saved in GUIDE_FORMATS. */
  guides: { points: Float32Array; uv: Float32Array; closest: ClosestGuides } | null;
}

export class App {
  private readonly viewer: Viewer;
  private readonly client: GenerationClient;
  /** Fits opened files onto the scalp off the page's thread. */
  private readonly aligner = new AlignClient();
  /** Reads opened files and writes saved ones off the page's thread. */
  private readonly files = new FileClient();
  /** How many files were given to open: a fit that ends after a newer file came is dropped. */
  private opening = 0;
  private readonly panel: ControlPanel;
  private readonly edits: EditFolder;
  /** What the newest request does (the progress line) and, for an edit, the name of what it edits. */
  private activity: keyof typeof ACTIVITY = 'generate';
  private editing = '';
  private readonly progress: ProgressBar;
  private readonly errors: ErrorBanner;
  private readonly notice: ErrorBanner;
  private readonly intake: FileIntake;
  private readonly help: HelpPanel;
  private readonly cameraKeys: CameraKeys;
  private readonly stats: HTMLElement;
  private backend = '';
  /** Why WebGPU, asked for, is not running (Ready.fallback): shown with every hairstyle's notice. */
  private engineNotice = '';
  /** The head mesh on screen (or its failure reported): a hairstyle is drawn with it. */
  private readonly head: Promise<void>;
  /** The mesh the chunks of the hairstyle being generated fill in (showStrands), until it comes whole. */
  private filling: HairMesh | null = null;
  /** Whether the worker has the models: until then it is generating the page's first hairstyle. */
  private modelsReady = false;
  private shown: Shown | null = null;
  /** The last recipe sent to the worker: what will be on screen once it answers. */
  private requested: Recipe = DEFAULT_RECIPE;
  /** The hash this page wrote, so its own writes are not taken for a pasted link. */
  private writtenHash = '';

  constructor(elements: AppElements, private readonly models: URL, engine: EngineChoice) {
    this.stats = elements.stats;
    this.progress = new ProgressBar(elements.progress);
    this.errors = new ErrorBanner(elements.error);
    this.notice = new ErrorBanner(elements.notice);
    // The worker first: it downloads the models and makes its first session (seconds) while the
    // page makes its WebGL context (most of a second) and draws the head. Its messages come
    // once the constructor is done.
    this.client = new GenerationClient(models, engine, {
      download: ({ loaded, total }) => this.progress.show(`Downloading the models: ${mb(loaded)} of ${mb(total)}`, loaded / total),
      ready: (ready) => this.ready(ready),
      stage: (stage, fraction) => this.progress.show(`${ACTIVITY[this.activity]}: ${stage}`, fraction),
      guides: (guides) => void this.showGuides(guides),
      strands: (start, strands) => this.showStrands(start, strands),
      result: (result) => void this.showResult(result),
      curls: (curls) => this.showCurls(curls),
      edited: (edited) => void this.showEdited(edited),
      error: (message) => this.fail(message),
    });
    // The head's download starts before the viewer, whose WebGL context takes most of a second.
    const head = HeadMesh.load(models);
    this.viewer = new Viewer(elements.viewport, (camera) => publish({ camera }), (frame) => publish({ frame }));
    this.cameraKeys = new CameraKeys((view) => this.viewer.setCamera(view));
    this.help = new HelpPanel(elements.help, elements.helpButton);
    // The head comes first, drawn while the worker loads the models (several seconds).
    this.head = this.showHead(head);

    const recipe = this.linkedRecipe() ?? DEFAULT_RECIPE;
    const settings = { ...recipe, colour: DEFAULT_COLOUR, view: 'dense' as const, backend: engine.backend };
    this.panel = new ControlPanel(elements.panel, settings, WRITE_FORMATS, {
      generate: () => this.fromPanel('generate'),
      recompose: () => this.fromPanel('recompose'),
      colour: () => this.recolour(),
      view: () => this.changeView(),
      camera: (view) => this.viewer.setCamera(view),
      save: (format) => this.save(format),
      saveRecipe: () => this.saveRecipe(),
      open: () => this.intake.pick(),
      copyLink: () => this.copyLink(),
      backend: () => this.switchBackend(),
    }, PAGE_MAX_STRANDS);
    this.edits = new EditFolder(this.panel.addFolder('edit'), {
      densify: () => this.edit(this.edits.densify()),
      recurl: () => this.edit(this.edits.recurl()),
      vary: () => this.edit(this.edits.vary()),
    });
    this.viewer.setViews(viewsOf(this.panel.settings.view));
    this.intake = new FileIntake(document.body, [...READ_FORMATS, '.json'], (name, bytes) => this.open(name, bytes),
      (message) => this.errors.show(message));

    // The worker queues this behind its model download.
    this.request('generate', recipe);
    window.addEventListener('hashchange', () => this.followLink());
  }

  dispose(): void {
    this.client.dispose();
    this.aligner.dispose();
    this.files.dispose();
    this.intake.dispose();
    this.help.dispose();
    this.cameraKeys.dispose();
    this.panel.dispose();
    this.viewer.dispose();
  }

  // -------------------------------------------------------------------- requests
  private request(kind: 'generate' | 'recompose', recipe: Recipe): void {
    this.requested = recipe;
    this.activity = 'generate';
    // The copy baseline has no curls: the one on screen serves the same hairstyle at any.
    const copy = needsCopy(this.panel.settings.view) && !(this.sameStrands(recipe) && this.shown?.hasCopy === true);
    // A slider's answers are drawn light as they come (showResult); nothing changes on screen yet,
    // and a frame asked for now would only hold the answer's back while the GPU drew it.
    publish({ state: 'generating', guidesShown: null, strandsShown: 0, shownAt: null });
    if (kind === 'generate') this.client.generate(recipe, copy);
    else if (!this.previewCurliness(recipe, copy)) this.client.recompose(recipe, copy);
    publish({ sent: { ...this.client.sent } });
  }

  /**
   * Another curliness of the hairstyle on screen, shown at once: its mesh moves the points along
   * its curls (HairMesh.showCurliness) until the worker's strands, kept out of the head, come.
   * They are asked for once the moved points are on screen: on two cores the worker's compose
   * and keep-out beside that frame made it twice as long. False where the mesh cannot.
   */
  private previewCurliness(recipe: Recipe, copy: boolean): boolean {
    const hair = this.viewer.get('hair');
    if (!(hair instanceof HairMesh) || !this.sameCurls(recipe) || !hair.showCurliness(recipe.curliness)) return false;
    this.viewer.busy();
    publish({ curlPreviews: window.__tress.curlPreviews + 1 });
    void this.viewer.shown().then((at) => {
      // A later request (the drag's next value) asks for its own strands.
      if (this.requested !== recipe) return;
      publish({ shownAt: at });
      this.client.recompose(recipe, copy);
      publish({ sent: { ...this.client.sent } });
    });
    return true;
  }

  /** Runs an edit (docs/edit.md) on the hairstyle on screen, which stays until the edit's comes. */
  private edit(edit: Edit): void {
    this.errors.clear();
    const shown = this.shown;
    if (shown === null) {
      this.errors.show('There is no hairstyle to edit yet');
      return;
    }
    if (edit.op === 'densify' && edit.strands > PAGE_MAX_STRANDS) {
      this.errors.show(`dense strands must be at most ${PAGE_MAX_STRANDS.toLocaleString('en-US')} in the page, got ${edit.strands}`);
      return;
    }
    this.activity = edit.op;
    this.editing = shown.name;
    this.progress.show(`${ACTIVITY[edit.op]} ${shown.name}…`, null);
    this.client.edit(edit, shown.hairstyle);
    publish({ state: 'generating', sent: { ...this.client.sent } });
  }

  private fromPanel(kind: 'generate' | 'recompose'): void {
    // A change in the panel answers whatever the last error complained of.
    this.errors.clear();
    try {
      this.request(kind, this.panel.recipe());
    } catch (error) {
      this.errors.show(message(error));
    }
  }

  private ready(ready: Ready): void {
    this.backend = ready.backend === 'webgpu'
      ? `WebGPU${ready.adapter === '' ? '' : ` (${ready.adapter})`}`
      : `WASM, ${ready.threads} thread${ready.threads === 1 ? '' : 's'}${ready.lanes > 1 ? ` + ${ready.lanes} strand lanes` : ''}`;
    publish({ backend: ready.backend });
    this.panel.setStyles(ready.styles);
    this.edits.setStyles(ready.styles);
    this.modelsReady = true;
    this.progress.show('Generating…', null);
    this.engineNotice = ready.fallback;
    if (ready.fallback !== '') this.showNotice('');
  }

  private async showHead(head: Promise<HeadMesh>): Promise<void> {
    try {
      const mesh = await head;
      mesh.setDiffuseOnly(this.viewer.software);
      this.viewer.set('head', mesh);
      await this.viewer.drawn();
      publish({ headDrawn: performance.now() });
    } catch (error) {
      this.errors.show(`Could not load the head mesh: ${message(error)}`);
    } finally {
      // index.html's picture of the head stood in for it until now.
      document.getElementById('head-picture')?.remove();
    }
  }

  /** The notice line: the engine's fallback, if any, and what `text` says of the hairstyle. */
  private showNotice(text: string): void {
    const lines = [this.engineNotice, text].filter((line) => line !== '');
    if (lines.length === 0) this.notice.clear();
    else this.notice.show(lines.join('. '));
  }

  private fail(text: string): void {
    // A preview of what failed stays, drawn whole.
    this.viewer.setPreview(false);
    this.progress.hide();
    this.errors.show(text);
    publish({ state: 'error' });
  }

  // -------------------------------------------------------------------- what is on screen
  private async showResult(result: Result): Promise<void> {
    // The recipe with it: the answer is here and drawing (whole once 'ready').
    publish({ state: 'drawing', recipe: result.recipe });
    const n = result.recipe.strands;
    const start = performance.now();
    const hairstyle = fromDense(n, N_POINTS, result.strands, { rootUv: result.rootUv });
    const colour = this.panel.settings.colour;
    // Another answer is on its way (a coalesced slider drag): this one is drawn light.
    if (this.client.busy) this.viewer.busy();
    const hair = this.viewer.get('hair');
    const before = this.shown;
    const filled = hair === this.filling && hair instanceof HairMesh && hair.strandCount === n;
    this.filling = null;
    this.viewer.setPreview(false);
    const r = result.recipe;
    if (filled) {
      // The mesh the chunks filled in: its strands as they are, whole.
      hair.setPoints(result.strands, r.curliness);
      this.viewer.quickly();
      this.viewer.set('guides', new GuideLines(result.guides, N_POINTS));
      this.viewer.set('copy', result.copy === null ? null : new HairMesh(result.copy, hairstyle.offsets, colour));
    } else if (this.sameStrands(result.recipe) && hair instanceof HairMesh) {
      // The hairstyle on screen with other curls: its guides and copy stay, its strands move,
      // drawn first as while a slider moves (a share of them, at once), then whole. New curls
      // come after it (showCurls); until then the old ones cannot move these points.
      if (!this.sameCurls(r)) hair.setCurls(null);
      hair.setPoints(result.strands, r.curliness);
      // A curliness asked for since, still to come, is shown as the drag's were.
      if (this.sameCurls(this.requested, r)) hair.showCurliness(this.requested.curliness);
      this.viewer.busy();
      if (result.copy !== null) this.viewer.set('copy', new HairMesh(result.copy, hairstyle.offsets, colour));
    } else {
      const mesh = this.hairMesh(result.strands, hairstyle.offsets);
      mesh.curliness = r.curliness;
      this.viewer.set('hair', mesh);
      // A new hairstyle: a share of it on screen in a light frame, the rest filling in.
      this.viewer.quickly();
      this.viewer.set('guides', new GuideLines(result.guides, N_POINTS));
      this.viewer.set('copy', result.copy === null ? null : new HairMesh(result.copy, hairstyle.offsets, colour));
    }
    const hasCopy = result.copy !== null || (before?.hasCopy === true && this.viewer.get('copy') !== undefined);
    const meshes = performance.now() - start;
    // total: the worker's stages and the meshes, from request to something to draw.
    const timings = { ...result.timings, meshes, total: (result.timings.total ?? 0) + meshes };
    this.shown = { hairstyle, recipe: r, name: `tress-${r.seed}-${r.curl_seed}`, hasCopy, note: '',
      guides: { points: result.guides, uv: result.guideUv, closest: result.closest } };
    this.writtenHash = recipeToHash(r);
    history.replaceState(null, '', this.writtenHash);
    // A recipe made with other models still runs; the user is told it is not the hairstyle it was made as.
    this.showNotice(result.notice);
    const shown = this.shown;
    // Not where the request's curliness was on screen already (previewCurliness).
    void this.viewer.shown().then((at) => {
      if (this.shown === shown && window.__tress.shownAt === null) publish({ shownAt: at });
    });
    await this.drawn(timings);
  }

  /**
   * A new hairstyle's guides, ahead of its strands: drawn as its hair (and as its guides) until
   * the strands come, so the head is not left bare, nor showing the hairstyle asked to be replaced,
   * for the seconds the strands take. Nothing is on screen to save or edit meanwhile.
   */
  private async showGuides(guides: Float32Array): Promise<void> {
    // Other curls of the hairstyle on screen keep it there until they come.
    if (this.activity !== 'generate' || this.sameStrands(this.requested)) return;
    const g = guides.length / (3 * N_POINTS);
    this.viewer.setPreview(true);
    this.viewer.set('hair', this.hairMesh(guides, fromDense(g, N_POINTS, guides).offsets));
    this.viewer.set('guides', new GuideLines(guides, N_POINTS));
    this.viewer.set('copy', null);
    this.shown = null;
    const hair = this.viewer.get('hair');
    const at = await this.viewer.shown();
    if (this.viewer.get('hair') === hair) publish({ guidesShown: at });
  }

  /**
   * Strands of the hairstyle being made, final, ahead of the rest: put in place in the mesh on
   * screen (the hairstyle's own, for other curls; else one made for it at the first chunk, its
   * strands not yet made at the origin, out of view), so the hair fills in chunk by chunk.
   */
  private showStrands(start: number, strands: Float32Array): void {
    if (this.activity !== 'generate') return;
    const n = this.requested.strands;
    let hair = this.viewer.get('hair');
    this.viewer.setPreview(true);
    if (!this.sameStrands(this.requested) && hair !== this.filling) {
      this.filling = this.hairMesh(new Float32Array(n * N_POINTS * 3), evenOffsets(n, N_POINTS));
      this.viewer.set('hair', this.filling);
      this.shown = null;
      hair = this.filling;
    }
    if (!(hair instanceof HairMesh) || hair.strandCount !== n) return;
    hair.setStrands(start, strands);
    this.viewer.requestRender();
    publish({ strandsShown: window.__tress.strandsShown + strands.length / (3 * N_POINTS) });
  }

  /** An edit's hairstyle: its dense strands drawn as hair, its guides as guides; saved whole. */
  private async showEdited(edited: Edited): Promise<void> {
    publish({ state: 'drawing', recipe: null });
    this.viewer.setPreview(false);
    const { hairstyle, dense, guides } = edited;
    const start = performance.now();
    const offsets = hairstyle.offsets.subarray(0, dense + 1);
    this.viewer.set('hair', this.hairMesh(hairstyle.points.subarray(0, 3 * offsets[dense]), offsets));
    this.viewer.set('guides', guides.length === 0 ? null : new GuideLines(guides, N_POINTS));
    this.viewer.set('copy', null);
    const meshes = performance.now() - start;
    const timings = { ...edited.timings, meshes, total: (edited.timings.total ?? 0) + meshes };
    const given = strandCount(hairstyle) - dense;
    const note = {
      densify: `${this.editing} densified (${given.toLocaleString('en-US')} guides kept, flagged)`,
      recurl: `${this.editing} re-curled`,
      vary: `a variation of ${this.editing}`,
    }[edited.op];
    this.shown = { hairstyle, recipe: null, name: `${this.editing}-${edited.op}`, hasCopy: false, note, guides: null };
    this.writtenHash = '';
    history.replaceState(null, '', location.pathname + location.search);
    this.showNotice('');
    await this.drawn(timings);
  }

  /** Reads a hairstyle file in the file worker and shows it (showHairstyle); a newer file drops it. */
  private async openHairstyle(name: string, bytes: Uint8Array): Promise<void> {
    if (!this.modelsReady) {
      this.errors.show(`${name} can be opened once the models have loaded`);
      return;
    }
    const ticket = ++this.opening;
    const label = `Opening ${name}…`;
    this.progress.show(label, null);
    let opened: Hairstyle;
    try {
      opened = await this.files.read(name, bytes);
    } catch (error) {
      // The hairstyle on screen stays; the message names the file.
      if (ticket === this.opening) this.errors.show(message(error));
      return;
    } finally {
      this.progress.hide(label);
    }
    if (ticket === this.opening) await this.showHairstyle(name, opened, ticket);
  }

  private async showHairstyle(name: string, opened: Hairstyle, ticket: number): Promise<void> {
    // Roots away from the skin: another frame or unit (CT2Hair's millimetres, +X up), fitted and
    // conformed to the head as `tress align` does; saving writes the fitted strands.
    this.progress.show(`Fitting ${name} onto the scalp…`, null);
    let fit: Alignment | null;
    try {
      fit = await this.aligner.align(opened);
    } finally {
      if (ticket === this.opening) this.progress.hide();
    }
    if (ticket !== this.opening) return;
    if (fit === null) {
      this.showOpened(name, opened, `${name} (opened)`);
      return;
    }
    const note = `${name} (opened; fitted onto the scalp: up ${fit.up}, front ${fit.front}, scale ${fit.scale.toPrecision(3)}, `
      + `roots ${fit.rootMedianMm.toFixed(1)} mm from the skin before conforming)`;
    const fitted = fit.hairstyle;
    const show = (): void => this.showOpened(name, fitted, note);
    if (fit.warnings.length === 0) show();
    // Not a whole hairstyle, by the look of it: the one on screen stays until the user says.
    else this.errors.show(`${name} does not look like a whole hairstyle: ${fit.warnings.join('; ')}`, { label: 'fit anyway', run: show });
  }

  private showOpened(name: string, hairstyle: Hairstyle, note: string): void {
    this.client.cancel();
    this.viewer.setPreview(false);
    publish({ state: 'drawing' });
    this.viewer.set('hair', this.hairMesh(hairstyle.points, hairstyle.offsets));
    this.viewer.set('guides', null);
    this.viewer.set('copy', null);
    this.showNotice('');
    this.shown = { hairstyle, recipe: null, name: name.replace(/\.[^.]*$/, ''), hasCopy: false, note, guides: null };
    // The link described the generated hairstyle, not this one.
    this.writtenHash = '';
    history.replaceState(null, '', location.pathname + location.search);
    void this.drawn({});
  }

  private async drawn(timings: Record<string, number>): Promise<void> {
    const shown = this.shown;
    await this.head;
    await this.viewer.drawn();
    // A slider's answer is drawn light first: 'ready' waits for the whole picture.
    await this.viewer.whole();
    if (shown !== this.shown || shown === null) return; // replaced while drawing
    const strands = strandCount(shown.hairstyle);
    const points = pointCount(shown.hairstyle);
    const what = shown.note === '' ? '' : `${shown.note} · `;
    this.stats.textContent = what + formatStats(strands, points, this.backend, timings);
    // A coalesced request still to answer: the page is not done yet.
    const state = this.client.busy ? 'generating' : 'ready';
    if (state === 'ready') this.progress.hide();
    publish({ state, strands, points, recipe: shown.recipe, timings });
  }

  /**
   * A hairstyle's curls, after the result that brought them: the mesh on screen moves along them
   * where they are its hairstyle's (not a newer one's, nor other curls').
   */
  private showCurls(curls: CurlsReply): void {
    const hair = this.viewer.get('hair');
    if (hair instanceof HairMesh && hair.strandCount === curls.recipe.strands && this.sameCurls(curls.recipe)) hair.setCurls(curls.curl);
  }

  /** Whether `recipe` has the strands and curls of `of` (default: what is on screen), but perhaps another curliness. */
  private sameCurls(recipe: Recipe, of: Recipe | null | undefined = this.shown?.recipe): boolean {
    return of !== undefined && of !== null && sameHairstyle(of, recipe) && of.curl_seed === recipe.curl_seed;
  }

  /** Whether the recipe's strands are those on screen, but for their curls (another curliness or curl seed). */
  private sameStrands(recipe: Recipe): boolean {
    const shown = this.shown?.recipe;
    return shown !== undefined && shown !== null && sameHairstyle(shown, recipe);
  }

  /** The dense strands' mesh, faint in the overlay view (HairMesh.setOverlay). */
  private hairMesh(points: Float32Array, offsets: Uint32Array): HairMesh {
    const mesh = new HairMesh(points, offsets, this.panel.settings.colour);
    mesh.setOverlay(this.panel.settings.view === 'overlay');
    return mesh;
  }

  private recolour(): void {
    for (const part of ['hair', 'copy']) {
      const mesh = this.viewer.get(part);
      if (mesh instanceof HairMesh) mesh.setColour(this.panel.settings.colour);
    }
    this.viewer.requestRender();
  }

  private changeView(): void {
    const mode = this.panel.settings.view;
    this.viewer.setViews(viewsOf(mode));
    const hair = this.viewer.get('hair');
    if (hair instanceof HairMesh) hair.setOverlay(mode === 'overlay');
    // The copy baseline is computed on demand: ask for it with the hairstyle on its way.
    if (needsCopy(mode) && this.shown !== null && this.shown.recipe !== null && !this.shown.hasCopy) {
      this.request('recompose', this.requested);
    }
  }

  // -------------------------------------------------------------------- links and files
  /** The recipe in the page's hash, if it has one; a bad link is reported and ignored. */
  private linkedRecipe(): Recipe | null {
    if (location.hash === '' || location.hash === '#') return null;
    try {
      return recipeFromHash(location.hash, PAGE_MAX_STRANDS);
    } catch (error) {
      this.errors.show(`The link's recipe cannot be used: ${message(error)}`);
      return null;
    }
  }

  private followLink(): void {
    if (location.hash === this.writtenHash) return;
    const recipe = this.linkedRecipe();
    if (recipe === null) return;
    this.panel.show(recipe);
    this.request('generate', recipe);
  }

  /** onnxruntime-web picks its build and backend once per worker: reload the page (the hash keeps the hairstyle). */
  private switchBackend(): void {
    const url = new URL(location.href);
    url.searchParams.set('backend', this.panel.settings.backend);
    location.assign(url.href);
  }

  private async copyLink(): Promise<boolean> {
    try {
      await navigator.clipboard.writeText(location.href);
      return true;
    } catch (error) {
      this.errors.show(`Could not copy the link (${message(error)}); the address bar holds it`);
      return false;
    }
  }

  private open(name: string, bytes: Uint8Array): void {
    try {
      if (name.toLowerCase().endsWith('.json')) {
        const recipe = recipeFromJson(JSON.parse(new TextDecoder().decode(bytes)), PAGE_MAX_STRANDS);
        this.panel.show(recipe);
        this.request('generate', recipe);
      } else {
        this.openHairstyle(name, bytes).catch((error: unknown) => this.errors.show(`${name}: ${message(error)}`));
      }
    } catch (error) {
      // The hairstyle on screen stays.
      this.errors.show(error instanceof FormatError ? error.message : `${name}: ${message(error)}`);
    }
  }

  /** Writes the hairstyle on screen in the file worker, the progress line saying so. */
  private async save(format: string): Promise<void> {
    if (this.shown === null) {
      this.errors.show('There is no hairstyle to save yet');
      return;
    }
    const { guides, hairstyle } = this.shown;
    const name = `${this.shown.name}${format}`;
    const label = `Saving ${name}…`;
    this.progress.show(label, null);
    try {
      const saved = guides !== null && GUIDE_FORMATS.has(format) ? { ...guides, pointsPerGuide: N_POINTS } : null;
      saveFile(name, await this.files.write(name, hairstyle, saved, (fraction) => this.progress.show(label, fraction)));
    } catch (error) {
      this.errors.show(`Could not save ${name}: ${message(error)}`);
    } finally {
      this.progress.hide(label);
    }
  }

  private saveRecipe(): void {
    const shown = this.shown;
    if (shown === null || shown.recipe === null) {
      this.errors.show(shown === null ? 'There is no hairstyle to save yet'
        : 'The hairstyle on screen was opened from a file, so it has no recipe to save');
      return;
    }
    const json = `${JSON.stringify(recipeToJson(shown.recipe), null, 2)}\n`;
    saveFile(`${shown.name}.recipe.json`, json, 'application/json');
  }
}

function message(error: unknown): string {
  return error instanceof Error ? error.message : String(error);
}

function mb(bytes: number): string {
  return `${(bytes / 1e6).toFixed(1)} MB`;
}
