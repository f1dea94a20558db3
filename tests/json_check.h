/* Tests: is a text one valid JSON value (a small recursive-descent validator, no allocation)? */
#ifndef ROTYRE_TEST_JSON_CHECK_H
#define ROTYRE_TEST_JSON_CHECK_H

#include <ctype.h>
#include <stdlib.h>
#include <string.h>

static int json_value_(const char **p);

static void json_ws_(const char **p)
{
    while (**p && isspace((unsigned char)**p)) ++*p;
}

static int json_string_(const char **p)
{
    if (**p != '"') return 0;
    for (++*p; **p && **p != '"'; ++*p) {
        if ((unsigned char)**p < 0x20) return 0; /* raw control characters are not allowed */
        if (**p == '\\') {
            ++*p;
            if (!**p || !strchr("\"\\/bfnrtu", **p)) return 0;
        }
    }
    if (**p != '"') return 0;
    ++*p;
    return 1;
}

static int json_number_(const char **p)
{
    char *end;
    if (!(**p == '-' || isdigit((unsigned char)**p))) return 0;
    strtod(*p, &end);
    if (end == *p) return 0;
    *p = end;
    return 1;
}

static int json_list_(const char **p, char open, char close, int object)
{
    if (**p != open) return 0;
    ++*p, json_ws_(p);
    if (**p == close) return ++*p, 1;
    for (;;) {
        json_ws_(p);
        if (object) {
            if (!json_string_(p)) return 0;
            json_ws_(p);
            if (*(*p)++ != ':') return 0;
        }
        if (!json_value_(p)) return 0;
        json_ws_(p);
        if (**p == ',') {
            ++*p;
            continue;
        }
        if (**p == close) return ++*p, 1;
        return 0;
    }
}

static int json_value_(const char **p)
{
    json_ws_(p);
    if (**p == '{') return json_list_(p, '{', '}', 1);
    if (**p == '[') return json_list_(p, '[', ']', 0);
    if (**p == '"') return json_string_(p);
    if (!strncmp(*p, "true", 4) || !strncmp(*p, "null", 4)) return *p += 4, 1;
    if (!strncmp(*p, "false", 5)) return *p += 5, 1;
    return json_number_(p);
}

/* 1 if s is exactly one JSON value (blanks around it allowed) */
static int json_valid(const char *s)
{
    if (!s) return 0;
    const char *p = s;
    if (!json_value_(&p)) return 0;
    json_ws_(&p);
    return *p == '\0';
}

#endif
