/**
 * The command-line tools' help, apart from the tools themselves: it needs only the
 * generated catalogue (committed), never the WASM build, so that `npm run experiment --
 * --help` answers on a fresh clone before anything is built (scripts/cli.sh runs this
 * file for -h and --help).
 *   tsx cli/help.ts experiment|audit
 */
import { pathToFileURL } from 'node:url';
import { CATALOGUE } from '../web/src/generated/catalogue';

export const EXPERIMENT_HELP = `usage:
  npm run experiment -- [--config FILE|URL | --figure ID --problem ID] [--presets A,B,…]
                        [--runs N] [--evals N] [--seed-base N] [--checkpoint N]
                        [--workers N] [--shard I/N] [--grid X,Y] --out DIR
  npm run experiment -- --extend DIR[,DIR…] [--runs N] [--presets A,B,…] [--shard I/N] --out DIR
  npm run experiment -- merge DIR… --out DIR

  --config      JSON file: {figure, physics, fitness} or {config, …}; or a share link (#share=v1.…)
  --figure      figure preset id (default star-man); --problem: problem preset id (default jump)
  --presets     comma-separated algorithm presets (default: the 19 of the study and CMA-ES)
  --runs        runs per preset (default 10)            --evals       evaluations per run (default 40000)
  --seed-base   seed of run 0 (default 0)               --checkpoint  best-so-far every N evaluations (default 100)
  --workers     worker threads (default: the CPU count) --shard       run shard I of N (1-based) of the jobs, or
                                                        auto: the Slurm array task or Kubernetes Indexed Job's
  --out         output directory (new or empty)         --title       a label for the plot
  --force       write into a non-empty --out             --quiet       no progress output
  --extend      DIR[,DIR…]: keep these studies' runs and run only the missing jobs (more --runs
                or --presets); their configuration, budget, seeds and grid are used
  --ablation    NAME=VALUE: run the presets that take it with one of the study's defaults changed:
                ${CATALOGUE.ablations.map((a) => `${a.name}=${a.values.slice(1).join('|')}`).join(', ')}
  --grid        X,Y: map every run on a behaviour grid and write each run's archive and map
                (archives/, atlas.csv); an axis is DESCRIPTOR[:MIN:MAX[:BINS]], e.g.
                airtime:0:2.5:20,distance:-5:5:20 (MAP-Elites presets use the default grid)
  descriptors: ${CATALOGUE.descriptors.map((d) => d.id).join(', ')}
  Numbers: plain, 1e4 or 40_000. Each option once.

  presets:  ${CATALOGUE.presets.map((p) => p.name).join(', ')}
  problems: ${CATALOGUE.problems.join(', ')}
  figures:  ${CATALOGUE.figures.join(', ')}`;

export const AUDIT_HELP = `usage: npm run audit -- results/DIR [--refine N] [--quiet]

  Re-simulates every run's best controller of a study at dt/N (default 4) and with each
  contact parameter ×¼ and ×4; writes DIR/audit.csv and DIR/audit.json (with a share link
  per run) and prints the table per preset.`;

const HELPS: Record<string, string> = { experiment: EXPERIMENT_HELP, audit: AUDIT_HELP };

if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) {
  const name = process.argv[2] ?? '';
  const text = HELPS[name];
  if (text === undefined) {
    console.error(`help: no help for '${name}' (one of ${Object.keys(HELPS).join(', ')})`);
    process.exitCode = 2;
  } else {
    console.log(text);
  }
}
