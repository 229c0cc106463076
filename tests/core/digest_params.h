/* digest_params.h — the one seed and case count of the host/target interval digest check. */
#ifndef EXPLORE_DIGEST_PARAMS_H
#define EXPLORE_DIGEST_PARAMS_H
#define INTERVAL_DIGEST_SEED 20261213u
#define INTERVAL_DIGEST_CASES 20000u
#endif
