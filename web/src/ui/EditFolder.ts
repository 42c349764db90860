// The panel's "edit" folder: densify, re-curl and variations of the hairstyle on screen
// (docs/edit.md), with their settings. Like the panel it keeps its own copy of the settings and
// says which button was pressed; the page decides what to run. Every button takes whatever is on
// screen: the worker's EditError says what an edit cannot take (too many curves to densify, too
// few strands to encode, a setting out of range), which a greyed-out button would not.
import type GUI from 'lil-gui';
import type { Controller } from 'lil-gui';
import { ANY, PRIOR } from '../hair/styles';
import type { Edit } from '../worker/messages';
import { CONTROL_HELP, type HelpKey } from './helpText';

export interface EditSettings {
  /** Dense strands densify grows. */
  strands: number;
  /** Densify's dense roots, the variation's noise and roots. */
  seed: number;
  curliness: number;
  curlSeed: number;
  /** Re-curl scales the hairstyle's own curls instead of drawing new ones. */
  ownCurls: boolean;
  /** Re-curl's curls: of the hairstyle's own encoding ('prior') or of a style of the package. */
  curlStyle: string;
  temperature: number;
}

export interface EditActions {
  densify(): void;
  recurl(): void;
  vary(): void;
}

/** tress densify / recurl / vary's defaults. */
const DEFAULTS: EditSettings = { strands: 10_000, seed: 0, curliness: 1, curlSeed: 0, ownCurls: false, curlStyle: PRIOR, temperature: 0.3 };

export class EditFolder {
  readonly settings: EditSettings = { ...DEFAULTS };
  private readonly curlStyle: Controller;

  constructor(folder: GUI, actions: EditActions) {
    const s = this.settings;
    const tip = (controller: Controller, key: HelpKey): Controller => {
      controller.domElement.title = CONTROL_HELP[key];
      return controller;
    };
    // No min or max: an out-of-range count reaches the worker's check and its message.
    tip(folder.add(s, 'strands').step(1).name('dense strands'), 'densify');
    tip(folder.add(s, 'seed').min(0).step(1).name('edit seed'), 'densify');
    tip(folder.add(actions, 'densify').name('densify guides'), 'densify');
    tip(folder.add(s, 'curliness', 0, 2, 0.01).name('edit curliness'), 'recurl');
    tip(folder.add(s, 'curlSeed').min(0).step(1).name('edit curl seed'), 'recurl');
    tip(folder.add(s, 'ownCurls').name('own curls'), 'recurl');
    // The package's style names arrive with the models (setStyles).
    this.curlStyle = tip(folder.add(s, 'curlStyle', curlStyleOptions([])).name('curls of'), 'recurl');
    tip(folder.add(actions, 'recurl').name('re-curl'), 'recurl');
    tip(folder.add(s, 'temperature', 0, 2, 0.01).name('variation temperature'), 'vary');
    tip(folder.add(actions, 'vary').name('variations'), 'vary');
  }

  densify(): Edit {
    const { strands, seed, curlSeed, curliness } = this.settings;
    return { op: 'densify', strands, seed, curlSeed, curliness };
  }

  recurl(): Edit {
    const { ownCurls, curlSeed, curliness, curlStyle } = this.settings;
    return { op: 'recurl', curlSeed: ownCurls ? null : curlSeed, curliness, style: curlStyle };
  }

  /** The package's styles, offered for re-curl's curls. */
  setStyles(names: readonly string[]): void {
    this.curlStyle.options(curlStyleOptions(names));
  }

  /** As many strands as the hairstyle has besides guides, as tress vary. */
  vary(): Edit {
    const { temperature, seed, curlSeed, curliness } = this.settings;
    return { op: 'vary', temperature, seed, strands: null, curlSeed, curliness };
  }
}

/** Re-curl's choices: the hairstyle's own encoding first (tress recurl's default), then the styles. */
function curlStyleOptions(names: readonly string[]): Record<string, string> {
  const options: Record<string, string> = { 'its own (encoding)': PRIOR };
  for (const name of names) options[name] = name;
  options[`${ANY} (a style by curl seed)`] = ANY;
  return options;
}
