/**
 * The core's refusals in words for people. The core names algorithms by id and
 * parameters by their JSON names ("gga: mutationRate is required"); the page says
 * "the Generational GA settings lack the mutation rate". The names come from the
 * catalogue (the core's own tables), so a new parameter reads well without a change here.
 */
import { familyName } from '../app/catalog';
import { CATALOGUE } from '../generated/catalogue';

const PARAMETERS = new Set<string>(CATALOGUE.algorithmParameters.map((p) => p.name));
const ALGORITHMS = new Set<string>(CATALOGUE.algorithms.map((a) => a.id));

/** "mutationRate" → "mutation rate", "CMA" stays. */
export const inWords = (name: string): string =>
  name.replace(/([a-z0-9])([A-Z])/g, '$1 $2').replace(/\b[A-Z](?=[a-z])/g, (c) => c.toLowerCase());

/** A core message in plain words (unchanged when it has none of the core's names in it). */
export function coreWords(message: string): string {
  let text = message.trim();
  const prefix = /^([a-z0-9]+): (.*)$/s.exec(text);
  let family = '';
  if (prefix && ALGORITHMS.has(prefix[1]!)) {
    family = familyName(prefix[1]!);
    text = prefix[2]!;
  }
  const required = /^(\w+) is required$/.exec(text);
  if (required && PARAMETERS.has(required[1]!)) {
    return `${family ? `the ${family} settings lack` : 'the settings lack'} the ${inWords(required[1]!)}`;
  }
  text = text.replace(/\b([a-z]+[A-Z]\w*)\b/g, (w) => (PARAMETERS.has(w) ? `the ${inWords(w)}` : w));
  return family ? `${family}: ${text}` : text;
}
