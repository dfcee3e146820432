/** A WebAssembly trap never reaches the user as a bare word. */
import { describe, expect, it } from 'vitest';
import { errorMessage, isTrap, trapMessage } from '../../web/src/wasm/core';

describe('WebAssembly traps in words', () => {
  it('turns "unreachable" (an allocation that failed) into what happened and what to change', () => {
    const m = errorMessage(new WebAssembly.RuntimeError('unreachable'));
    expect(m).toMatch(/ran out of memory/);
    expect(m).toMatch(/shorter duration, a longer control interval or fewer rods/);
    expect(m).not.toBe('unreachable');
    expect(trapMessage('memory access out of bounds')).toMatch(/ran out of memory/);
  });

  it('explains any other trap as an internal error, and leaves the core’s own sentences alone', () => {
    expect(errorMessage(new WebAssembly.RuntimeError('integer divide by zero'))).toMatch(/internal error .*please report it/);
    const refusal = new Error('physics: 10,000,000 control ticks per evaluation … are too many');
    expect(isTrap(refusal)).toBe(false);
    expect(errorMessage(refusal)).toBe(refusal.message);
    // A trap passed on between threads keeps only its name.
    const copied = Object.assign(new Error('unreachable'), { name: 'RuntimeError' });
    expect(isTrap(copied)).toBe(true);
  });
});
