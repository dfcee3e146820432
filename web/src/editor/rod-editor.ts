/**
 * The rod-structure editor on a canvas: add a rod from a node, drag nodes, delete rods
 * and nodes, set length, mass and joint limits, mark nodes that must not touch the
 * ground, pick the reference rod; undo and redo; live validation that points at the
 * offending rod or node. The drawn pose is the figure's initial pose.
 *
 *     const ed = mountRodEditor(el, {
 *       figure,                                   // the core's figure JSON (parsed)
 *       onChange: (figure, check) => …,           // after every edit
 *       validate: (json) => core.validate_figure(json),
 *       layout: (figure) => ({ genomeLen, joints, senses, rules }),   // optional
 *     });
 *
 * It lives in rod/: the state and its reducer (state.ts), the canvas layers (draw.ts),
 * the side panel (form.ts) and the DOM wiring around them (mount.ts).
 */
export type { FigureCheck } from './check';
export { type LayoutInfo, mountRodEditor, type RodEditor, type RodEditorOptions } from './rod/mount';
export type { Tool } from './rod/state';
