// The view modes of the panel and what each shows. Part names are those the
// page gives the Viewer: the head, the dense hair, its guides, and the nearest-guide copy baseline.
import type { View } from '../render/Viewer';

export const VIEW_MODES = ['dense', 'guides', 'overlay', 'side by side', 'learned vs nearest-guide copy'] as const;
export type ViewMode = (typeof VIEW_MODES)[number];

const LAYOUTS: Record<ViewMode, readonly View[]> = {
  dense: [{ parts: ['head', 'hair'] }],
  guides: [{ parts: ['head', 'guides'] }],
  overlay: [{ parts: ['head', 'hair', 'guides'] }],
  'side by side': [
    { parts: ['head', 'guides'], label: 'guides' },
    { parts: ['head', 'hair'], label: 'dense strands' },
  ],
  'learned vs nearest-guide copy': [
    { parts: ['head', 'hair'], label: 'learned densification' },
    { parts: ['head', 'copy'], label: 'nearest-guide copy (no curls)' },
  ],
};

export function viewsOf(mode: ViewMode): readonly View[] {
  return LAYOUTS[mode];
}

/** Whether the mode shows the nearest-guide copy, which the worker computes only when asked. */
export function needsCopy(mode: ViewMode): boolean {
  return LAYOUTS[mode].some((view) => view.parts.includes('copy'));
}
