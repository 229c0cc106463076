/*
 * status.h — status codes of the exploration core and the assertion hook.
 */
#ifndef EXPLORE_STATUS_H
#define EXPLORE_STATUS_H

/// Result of every fallible core call. Zero is success; negative values are failures.
typedef enum explore_status {
    EXPLORE_OK = 0,            ///< done
    EXPLORE_ERR_ARG = -1,      ///< an argument broke the call's contract (NULL, out of range)
    EXPLORE_ERR_FULL = -2,     ///< a fixed pool is full; nothing was written
    EXPLORE_ERR_BAD_INPUT = -3,///< outside data failed a check (counted by the caller)
    EXPLORE_ERR_EMPTY = -4,    ///< an intersection or search came out empty
    EXPLORE_ERR_OVERFLOW = -5, ///< a result would not fit its integer type
    EXPLORE_ERR_STALE = -6,    ///< a handle refers to an object that has been reused
} explore_status_t;

/// Short constant name of a status ("EXPLORE_ERR_FULL"), for logs; never NULL.
const char *explore_status_name(explore_status_t status);

/*
 * Assertion hook: a broken internal invariant (a bug in the core, never bad outside data)
 * calls explore_assert_fail(), which the platform supplies: the host process prints and
 * aborts, the tests turn it into a cmocka failure, the Cortex-M build stops the robot.
 */
void explore_assert_fail(const char *file, int line, const char *expr);

#ifdef EXPLORE_NO_ASSERT
#define EXPLORE_ASSERT(expr) ((void)0)
#else
#define EXPLORE_ASSERT(expr) \
    ((expr) ? (void)0 : explore_assert_fail(__FILE__, __LINE__, #expr))
#endif

#endif /* EXPLORE_STATUS_H */
