/*
 * options.h — the command-line options the host programs share: the explorer's settings
 * (--mode, --search, --robot-radius-mm, --standoff-mm, --cruise-mm-s, --odom-*) and the
 * helpers that read a value, a name, a count, a duration or a setting within its limits; and
 * the stop signals' handling, the same in every one of them.
 *
 * explore-firmware (the core on LCM) and explore-link (LCM to a controller over the serial link)
 * both build an explorer_def_t from the same spellings, ranges and messages: the one here.
 * A bad option is a usage error: one line "PROGRAM: ..." on stderr naming the option, and exit
 * status 2 (docs/DESIGN.md, Frame checks and rejections: the firmware's command line).
 *
 *     options_parser_t p = options_parser("explore-link", argc, argv);
 *     options_explorer_t ex = options_explorer_default();
 *     for (p.i = 1; p.i < argc; ++p.i) {
 *         if (options_explorer_arg(&p, &ex)) continue;
 *         const char *v = options_value(&p, "--device");
 *         ...
 *     }
 *     options_explorer_finish(&p, &ex);
 */
#ifndef EXPLORE_HOST_OPTIONS_H
#define EXPLORE_HOST_OPTIONS_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "explore/explorer.h"

/// Explorer settings accepted on the command line: the ranges explorer_init accepts.
#define OPTIONS_ROBOT_RADIUS_MIN_MM 50
#define OPTIONS_ROBOT_RADIUS_MAX_MM 2000
#define OPTIONS_STANDOFF_MIN_MM 50
#define OPTIONS_STANDOFF_MAX_MM 2000
#define OPTIONS_CRUISE_MIN_MM_S 50
#define OPTIONS_CRUISE_MAX_MM_S 3000

/// Two-level stringification, for limits in --help texts.
#define OPTIONS_STR_(x) #x
#define OPTIONS_STR(x) OPTIONS_STR_(x)

/// Where the parse is: the program's name (the prefix of every message), the arguments and the
/// index of the one being read.
typedef struct options_parser {
    const char *program;
    int argc;
    char **argv;
    int i;
} options_parser_t;

/// A parser of `argv` for `program`, at argument 1.
options_parser_t options_parser(const char *program, int argc, char **argv);

/// The value of option `name` when argv[p->i] is "NAME VALUE" (p->i then moves to VALUE) or
/// "NAME=VALUE"; NULL when the argument is another option. Exits 2 ("NAME needs a value")
/// when NAME is the last argument.
const char *options_value(options_parser_t *p, const char *name);

/// Exits 2 with "bad value 'VALUE' for NAME (see --help)".
__attribute__((noreturn)) void options_bad_value(const options_parser_t *p, const char *name,
                                                 const char *value);

/// Exits 2 with "unknown argument 'ARG' (see --help)" for argv[p->i].
__attribute__((noreturn)) void options_unknown(const options_parser_t *p);

/// A name (a channel, a file, a device): any non-empty text, or exit 2 (options_bad_value).
const char *options_name(const options_parser_t *p, const char *name, const char *value);

/// A whole non-negative decimal number no larger than `max`, or exit 2 (options_bad_value).
unsigned long long options_count(const options_parser_t *p, const char *name, const char *value,
                                 unsigned long long max);

/// A number of seconds, 0 .. 1e9 (fractions allowed), or exit 2 (options_bad_value).
double options_seconds(const options_parser_t *p, const char *name, const char *value);

/// A whole decimal number within [min, max] of `unit`, or exit 2: "bad value 'V' for NAME:
/// want a whole number of UNIT" or "NAME V is out of range: want MIN..MAX UNIT".
int32_t options_setting(const options_parser_t *p, const char *name, const char *value, long min,
                        long max, const char *unit);

/// The explorer's settings as the command line gives them.
typedef struct options_explorer {
    explorer_def_t def;          ///< explorer_default_def() with the options applied
    bool mode_given;             ///< --mode was given
    bool search_given;           ///< --search was given
} options_explorer_t;

/// explorer_default_def(), nothing given.
options_explorer_t options_explorer_default(void);

/// Take argv[p->i] when it is one of the explorer's options (--mode, --search,
/// --robot-radius-mm, --standoff-mm, --cruise-mm-s, --odom-trans-permille, --odom-trans-mm,
/// --odom-rot-permille, --odom-rot-bam-per-m, --odom-rot-bam): true then (a bad value exits 2);
/// false when it is not.
bool options_explorer_arg(options_parser_t *p, options_explorer_t *o);

/// After the last argument: --search implies --mode search and conflicts with another --mode;
/// --mode search needs --search. Exits 2 on a conflict.
void options_explorer_finish(const options_parser_t *p, options_explorer_t *o);

/// The --help lines of the explorer's options, with their ranges and defaults.
void options_explorer_usage(FILE *out);

/// Call `on_signal` at SIGINT and SIGTERM, without SA_RESTART (a signal ends the current wait);
/// with `ignore_sigpipe`, a write to a peer that is gone is a write error, not the process's end.
void options_catch_signals(void (*on_signal)(int), bool ignore_sigpipe);

/// "explore", "search", "hold" (or "unknown").
const char *options_mode_name(explorer_mode_t mode);

#endif /* EXPLORE_HOST_OPTIONS_H */
