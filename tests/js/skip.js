// The one way the JS and browser suites skip: skipReason(why) gives the value for node:test's
// `skip` option (false when nothing is missing) and prints why on the test log. Under
// TETSPRAY_REQUIRE_ALL=1 (scripts/test and `npm test` set it) a skip is a failure instead: it
// throws an Error with the same message, which fails the test or the whole file it is called in.

export const requireAll = process.env.TETSPRAY_REQUIRE_ALL === '1';

/**
 * @param {string | null | undefined} why  what is missing, or nothing
 * @param {string} what  the tests that would skip, for the log line
 * @param {{ sharedData?: boolean }} [options]  sharedData: a skip for want of ../shared/data
 * @returns {string | false}
 */
export function skipReason(why, what, { sharedData = false } = {}) {
  if (!why) return false;
  const message = `${what} skipped: ${why}`;
  // scripts/test on a checkout without ../shared/data (never CI): the real-mesh tests alone skip.
  const allowed = sharedData && process.env.TETSPRAY_ALLOW_NO_SHARED_DATA === '1';
  if (requireAll && !allowed) throw new Error(`${message} (TETSPRAY_REQUIRE_ALL=1 turns this skip into a failure)`);
  console.log(`# ${message}`);
  return message;
}
