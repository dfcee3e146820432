/**
 * A chart container's size, read when it changes instead of at every redraw: reading
 * `clientWidth` after the DOM changed forces a layout of the page, and charts are redrawn
 * while runs go on and the workers need the cores (a comparison's every few seconds). A
 * ResizeObserver's callback runs after layout, so reading the size there forces none.
 */
export interface WatchedSize {
  /** The container's size (at least the minimum given), as of its last change. */
  size(): { width: number; height: number };
  disconnect(): void;
}

export function watchSize(
  container: HTMLElement,
  min: { width: number; height: number },
  onResize: (size: { width: number; height: number }) => void,
): WatchedSize {
  let known: { width: number; height: number } | null = null;
  const read = (): { width: number; height: number } => ({
    width: Math.max(min.width, container.clientWidth),
    height: Math.max(min.height, container.clientHeight),
  });
  const ro = new ResizeObserver(() => {
    known = read();
    onResize(known);
  });
  ro.observe(container);
  return {
    size: () => {
      known ??= read();
      return known;
    },
    disconnect: () => ro.disconnect(),
  };
}
