// Files the user gives the page, by the file picker or dropped anywhere on it. Sizes are checked
// before a byte is read, so a mistaken 4 GB drop costs nothing.
import { MAX_FILE_BYTES } from '../settings';

export class FileIntake {
  private readonly input = document.createElement('input');
  private readonly listeners: [string, (event: DragEvent) => void][];

  /**
   * @param accept the extensions offered in the picker ('.hair', ...).
   * @param onFile gets each file's name and bytes.
   */
  constructor(
    private readonly target: HTMLElement,
    accept: readonly string[],
    private readonly onFile: (name: string, bytes: Uint8Array) => void,
    private readonly onError: (message: string) => void,
  ) {
    this.input.type = 'file';
    this.input.accept = accept.join(',');
    this.input.hidden = true;
    this.input.addEventListener('change', () => {
      const file = this.input.files?.[0];
      this.input.value = ''; // so picking the same file again fires change again
      if (file !== undefined) void this.read(file);
    });
    target.append(this.input);
    this.listeners = [
      ['dragover', (event) => {
        event.preventDefault();
        target.classList.add('dropping');
      }],
      ['dragleave', () => target.classList.remove('dropping')],
      ['drop', (event) => {
        event.preventDefault();
        target.classList.remove('dropping');
        const files = event.dataTransfer?.files;
        if (files === undefined || files.length === 0) return;
        if (files.length > 1) this.onError(`Drop one file at a time; opening only ${files[0].name}`);
        void this.read(files[0]);
      }],
    ];
    for (const [type, listener] of this.listeners) target.addEventListener(type, listener as EventListener);
  }

  /** Opens the file picker. */
  pick(): void {
    this.input.click();
  }

  dispose(): void {
    for (const [type, listener] of this.listeners) this.target.removeEventListener(type, listener as EventListener);
    this.input.remove();
  }

  private async read(file: File): Promise<void> {
    if (file.size > MAX_FILE_BYTES) {
      this.onError(`${file.name} is ${megabytes(file.size)}; the page opens files up to ${megabytes(MAX_FILE_BYTES)}`);
      return;
    }
    try {
      this.onFile(file.name, new Uint8Array(await file.arrayBuffer()));
    } catch (error) {
      this.onError(`Could not read ${file.name}: ${error instanceof Error ? error.message : String(error)}`);
    }
  }
}

function megabytes(bytes: number): string {
  return `${(bytes / (1024 * 1024)).toFixed(1)} MB`;
}
