/**
 * Type-level equality, for checking at build time that a schema's type is the core's
 * (generated from its Rust types): `Expect<Same<A, B>>` compiles only if A and B are the
 * same type — not merely assignable each way, so a field that one side lacks, or has as
 * optional where the other requires it, fails the build.
 */

/** `T` with intersections merged, at every depth (`{a} & {b}` is `{a, b}`). */
type Plain<T> = T extends object ? { [K in keyof T]: Plain<T[K]> } : T;

export type Same<A, B> = (<T>() => T extends Plain<A> ? 1 : 2) extends <T>() => T extends Plain<B> ? 1 : 2 ? true : false;

/** Compiles only for `true`. */
export type Expect<T extends true> = T;
