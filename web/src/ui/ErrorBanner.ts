// The page's error line: every failure a user should know of shows here, not only in the console.
// The notice line (what a user should know of a hairstyle that did not fail) is one too.
export class ErrorBanner {
  private readonly text: HTMLElement;

  /** @param root an element holding a `.message` element and a `button` that dismisses it. */
  constructor(private readonly root: HTMLElement) {
    const text = root.querySelector<HTMLElement>('.message');
    const close = root.querySelector<HTMLButtonElement>('button');
    if (text === null || close === null) throw new Error('The error banner needs a .message element and a button');
    this.text = text;
    close.addEventListener('click', () => this.clear());
  }

  show(message: string): void {
    this.text.textContent = message;
    this.root.hidden = false;
  }

  clear(): void {
    this.root.hidden = true;
    this.text.textContent = '';
  }
}
