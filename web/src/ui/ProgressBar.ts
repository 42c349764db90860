// A labelled progress bar for the model download, the stages of a long generation and the page's
// other long work (saving, opening and fitting files).
export class ProgressBar {
  private readonly bar: HTMLProgressElement;
  private readonly label: HTMLElement;

  /** @param root an element holding a `progress` element and a `.label` element. */
  constructor(private readonly root: HTMLElement) {
    const bar = root.querySelector('progress');
    const label = root.querySelector<HTMLElement>('.label');
    if (bar === null || label === null) throw new Error('The progress bar needs a progress element and a .label element');
    this.bar = bar;
    this.label = label;
  }

  /** @param fraction 0..1, or null for work of unknown length. */
  show(label: string, fraction: number | null): void {
    this.label.textContent = label;
    if (fraction === null) this.bar.removeAttribute('value');
    else this.bar.value = Math.min(Math.max(fraction, 0), 1);
    this.root.hidden = false;
  }

  /** @param label hide only while the bar still says this: another piece of work may have taken it over. */
  hide(label?: string): void {
    if (label === undefined || this.label.textContent === label) this.root.hidden = true;
  }
}
