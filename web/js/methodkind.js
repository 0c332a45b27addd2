// What kind of planner each method is, in one place (issue 23's review: the method name was
// compared as a string at many sites). GET /api/methods says whether a method searches
// (`search`, methods.isSearch); which search it is and its rollout policy are named here
// once, and every caption, table and panel asks these functions.
const FAMILY = { mcts: 'standard', 'sliding-mcts': 'sliding', 'fast-mcts-random': 'fast', 'fast-mcts-expert': 'fast' };

// 'standard' (standard MCTS), 'sliding' (Sliding-MCTS), 'fast' (Fast-MCTS) or 'gait'.
export const family = (method) => FAMILY[method || ''] || 'gait';
export const isFast = (method) => family(method) === 'fast';
export const isSliding = (method) => family(method) === 'sliding';
export const isStandard = (method) => family(method) === 'standard';
// The rollout policy of a Fast-MCTS method (the expert is the free gait).
export const usesExpert = (method) => method === 'fast-mcts-expert';
export const rolloutPolicy = (method) => (usesExpert(method) ? 'expert' : 'random');
