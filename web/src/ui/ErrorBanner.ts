// The page's error line: every failure a user should know of shows here, not only in the console.
// The notice line (what a user should know of a hairstyle that did not fail) is one too. A line
// may offer a way to go on anyway (an opened file that does not look like a whole hairstyle).
export interface BannerAction {
  label: string;
  run: () => void;
}

export class ErrorBanner {
  private readonly text: HTMLElement;
  private readonly close: HTMLButtonElement;
  /** The action's button, there only while the line offers one. */
  private action: HTMLButtonElement | null = null;

  /** @param root an element holding a `.message` element and a `button` that dismisses it. */
  constructor(private readonly root: HTMLElement) {
    const text = root.querySelector<HTMLElement>('.message');
    const close = root.querySelector<HTMLButtonElement>('button');
    if (text === null || close === null) throw new Error('The error banner needs a .message element and a button');
    this.text = text;
    this.close = close;
    close.addEventListener('click', () => this.clear());
  }

  /** Shows `message`; with `action`, a button that clears the line and runs it. */
  show(message: string, action?: BannerAction): void {
    this.text.textContent = message;
    this.action?.remove();
    this.action = null;
    if (action !== undefined) {
      const button = document.createElement('button');
      button.type = 'button';
      button.className = 'action';
      button.textContent = action.label;
      button.addEventListener('click', () => {
        this.clear();
        action.run();
      });
      this.close.before(button);
      this.action = button;
    }
    this.root.hidden = false;
  }

  clear(): void {
    this.root.hidden = true;
    this.text.textContent = '';
    this.action?.remove();
    this.action = null;
  }
}
