// The camera's keyboard shortcuts: R reset, F front, S side, B back. Keys typed into a field (a
// seed, a strand count, a dropdown) or with Ctrl, Alt or Cmd held are the field's or the browser's,
// never the camera's.
import type { CameraView } from '../render/Viewer';

/** The key (lower case) for each camera view a key reaches; 'frame' is the view's double-click. */
export const CAMERA_KEYS: Readonly<Record<string, Exclude<CameraView, 'frame'>>> = {
  r: 'reset', f: 'front', s: 'side', b: 'back',
};

export class CameraKeys {
  private readonly onKey = (event: KeyboardEvent): void => {
    if (event.ctrlKey || event.altKey || event.metaKey || event.repeat || typesText(event.target)) return;
    const view = CAMERA_KEYS[event.key.toLowerCase()];
    if (view === undefined) return;
    event.preventDefault();
    this.move(view);
  };

  constructor(private readonly move: (view: CameraView) => void) {
    document.addEventListener('keydown', this.onKey);
  }

  dispose(): void {
    document.removeEventListener('keydown', this.onKey);
  }
}

/** Whether a key pressed in `target` goes into text or a choice: an input, select, textarea or editable element. */
function typesText(target: EventTarget | null): boolean {
  if (!(target instanceof HTMLElement)) return false;
  return target.isContentEditable || target.closest('input, select, textarea') !== null;
}
