/* status.c — names of the core's status codes, for logs and telemetry. */
#include "explore/status.h"

const char *explore_status_name(explore_status_t status)
{
    switch (status) {
    case EXPLORE_OK: return "EXPLORE_OK";
    case EXPLORE_ERR_ARG: return "EXPLORE_ERR_ARG";
    case EXPLORE_ERR_FULL: return "EXPLORE_ERR_FULL";
    case EXPLORE_ERR_BAD_INPUT: return "EXPLORE_ERR_BAD_INPUT";
    case EXPLORE_ERR_EMPTY: return "EXPLORE_ERR_EMPTY";
    case EXPLORE_ERR_OVERFLOW: return "EXPLORE_ERR_OVERFLOW";
    case EXPLORE_ERR_STALE: return "EXPLORE_ERR_STALE";
    }
    return "EXPLORE_ERR_UNKNOWN";
}
