/**
 * The core's JSON results, typed with the types generated from its Rust structs
 * (../generated/core-types.ts). The text crosses the WASM boundary as it is; these name
 * what it holds, so no call site spells out a result's shape. Runtime-agnostic.
 */
import type { AlgorithmPreset, Audit, Config, FigureCheck, GenomeLayout, Grid, Presets } from '../generated/core-types';

const parse = <T>(json: string): T => JSON.parse(json) as T;

/** `presets_json()`: figure and problem presets, default physics and configuration. */
export const parsePresets = (json: string): Presets => parse(json);

/** `algorithm_presets_json()`: every algorithm preset with its parameters. */
export const parseAlgorithmPresets = (json: string): AlgorithmPreset[] => parse(json);

/** `default_config_json()`: the default configuration, every field given (`physics` too, which a `Config` may omit). */
export const parseCoreConfig = (json: string): Required<Config> => parse(json);

/** `Core.layout_json()`: the genome layout of the configuration's figure. */
export const parseLayout = (json: string): GenomeLayout => parse(json);

/** `validate_figure(json)`: whether a figure is valid, and what is wrong with it. */
export const parseFigureCheck = (json: string): FigureCheck => parse(json);

/** `Core.audit(genome, refine)`: one motion's physical record and its fitness under varied physics. */
export const parseAudit = (json: string): Audit => parse(json);

/** `SearchRun.grid_json()`: the run's behaviour grid, null for a run that maps nothing. */
export const parseGrid = (json: string): Grid | null => parse(json);
