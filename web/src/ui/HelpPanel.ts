// The about/help panel: what the page does (the paper's three levels) and one line per control,
// opened by the header's "?" button, closed by its own button or Escape. The control lines are
// helpText.ts's, the panel's tooltips, so both say the same.
import { CONTROL_HELP, HELP_LABELS, type HelpKey } from './helpText';

export class HelpPanel {
  private readonly close: HTMLButtonElement;
  private readonly onOpen = (): void => this.show();
  private readonly onClose = (): void => this.hide();
  private readonly onKey = (event: KeyboardEvent): void => {
    if (event.key === 'Escape' && !this.root.hidden) this.hide();
  };

  /**
   * @param root the panel (hidden until opened): a `button.close` and a `dl.controls` the control
   *   lines fill.
   * @param opener the button that opens it.
   */
  constructor(private readonly root: HTMLElement, private readonly opener: HTMLButtonElement) {
    const close = root.querySelector<HTMLButtonElement>('button.close');
    const list = root.querySelector<HTMLElement>('dl.controls');
    if (close === null || list === null) throw new Error('The help panel needs a button.close and a dl.controls');
    this.close = close;
    for (const key of Object.keys(CONTROL_HELP) as HelpKey[]) {
      const term = document.createElement('dt');
      term.textContent = HELP_LABELS[key];
      const line = document.createElement('dd');
      line.textContent = CONTROL_HELP[key];
      list.append(term, line);
    }
    opener.addEventListener('click', this.onOpen);
    close.addEventListener('click', this.onClose);
    document.addEventListener('keydown', this.onKey);
  }

  show(): void {
    this.root.hidden = false;
    this.opener.setAttribute('aria-expanded', 'true');
    // Escape and Enter work at once, without a click into the panel first.
    this.close.focus();
  }

  hide(): void {
    this.root.hidden = true;
    this.opener.setAttribute('aria-expanded', 'false');
  }

  dispose(): void {
    this.opener.removeEventListener('click', this.onOpen);
    this.close.removeEventListener('click', this.onClose);
    document.removeEventListener('keydown', this.onKey);
  }
}
