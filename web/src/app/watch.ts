/**
 * The Watch view's state: which controller is replayed (and its trace), and the replay
 * clock — playing or paused, speed, time. Pure updates; the view advances the clock with
 * `watch-tick` from requestAnimationFrame.
 */
import type { ConfigJson } from './catalog';
import type { Trace } from '../render/trace';

export const SPEEDS = [0.25, 0.5, 1, 2, 4] as const;

export interface WatchSource {
  /** Which view or run it came from, e.g. "run-1", "test". */
  origin: string;
  /** One line for the header: "SPHC-1, seed 0 · best after 12,340 of 40,000 evaluations". */
  label: string;
  genome: Float64Array;
  config: ConfigJson;
  /** Fitness as the search scored it (the trace's own fitness must equal it). */
  fitness: number;
  /** The figure's must-not-touch nodes (drawn in their own colour). */
  noTouch: number[];
  /** Evaluations done when this controller was the best, if it came from a run. */
  evaluations?: number;
}

export interface WatchState {
  source: WatchSource | null;
  trace: Trace | null;
  /** Why the trace could not be computed (a bad genome, a configuration the core refuses). */
  error: string | null;
  /** Fitness in words (`Core.describe_fitness`). */
  fitnessText: string;
  playing: boolean;
  speed: number;
  /** Replay time (s of simulated time). */
  time: number;
  loop: boolean;
  /** A replay being computed off the page (too long to compute here), with its progress 0–1. */
  pending: { label: string; progress: number } | null;
}

export const initialWatch: WatchState = {
  source: null,
  trace: null,
  error: null,
  fitnessText: '',
  playing: false,
  speed: 1,
  time: 0,
  loop: true,
  pending: null,
};

export type WatchAction =
  | { type: 'watch-load'; source: WatchSource; trace: Trace | null; error: string | null; fitnessText: string; autoplay?: boolean }
  | { type: 'watch-play' }
  | { type: 'watch-pause' }
  | { type: 'watch-toggle' }
  | { type: 'watch-speed'; speed: number }
  | { type: 'watch-seek'; time: number }
  | { type: 'watch-loop'; loop: boolean }
  | { type: 'watch-tick'; dt: number }
  | { type: 'watch-pending'; label: string; progress: number }
  | { type: 'watch-pending-end' };

const clampTime = (state: WatchState, t: number): number => Math.min(Math.max(0, Number.isFinite(t) ? t : 0), state.trace?.duration ?? 0);

/** The nearest offered speed to `speed`. */
export function snapSpeed(speed: number): number {
  let best: number = SPEEDS[0];
  for (const s of SPEEDS) if (Math.abs(Math.log(s / speed)) < Math.abs(Math.log(best / speed))) best = s;
  return Number.isFinite(speed) && speed > 0 ? best : 1;
}

export function updateWatch(state: WatchState, action: WatchAction): WatchState {
  switch (action.type) {
    case 'watch-load': {
      // A new best of the same run keeps the replay going where it is (the figure simply
      // moves better from then on); anything else starts from t = 0.
      const sameOrigin = state.source?.origin === action.source.origin;
      const next: WatchState = {
        ...state,
        source: action.source,
        trace: action.trace,
        error: action.error,
        fitnessText: action.fitnessText,
        playing: action.trace ? (action.autoplay ?? state.playing) : false,
        pending: null,
      };
      return { ...next, time: sameOrigin ? clampTime(next, state.time) : 0 };
    }
    case 'watch-play': {
      if (!state.trace) return state;
      const atEnd = state.time >= state.trace.duration;
      return { ...state, playing: true, time: atEnd ? 0 : state.time };
    }
    case 'watch-pause':
      return state.playing ? { ...state, playing: false } : state;
    case 'watch-toggle':
      return updateWatch(state, { type: state.playing ? 'watch-pause' : 'watch-play' });
    case 'watch-speed':
      return { ...state, speed: snapSpeed(action.speed) };
    case 'watch-seek':
      return { ...state, time: clampTime(state, action.time) };
    case 'watch-loop':
      return { ...state, loop: action.loop };
    case 'watch-pending':
      return { ...state, pending: { label: action.label, progress: Math.min(Math.max(action.progress, 0), 1) } };
    case 'watch-pending-end':
      return state.pending ? { ...state, pending: null } : state;
    case 'watch-tick': {
      if (!state.playing || !state.trace) return state;
      const duration = state.trace.duration;
      // A hidden tab's first frame back can bring a long dt: never skip more than 0.25 s.
      const t = state.time + Math.min(Math.max(action.dt, 0), 0.25) * state.speed;
      if (t < duration) return { ...state, time: t };
      if (state.loop && duration > 0) return { ...state, time: t - duration * Math.floor(t / duration) };
      return { ...state, time: duration, playing: false };
    }
  }
}
