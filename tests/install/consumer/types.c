/* consumer_types — the generated C LCM bindings from the installed package: one motion command
 * encoded and decoded again. */
#include <stdio.h>

#include "explore_motion_cmd_t.h"

int main(void)
{
    explore_motion_cmd_t cmd = {0};
    cmd.seq = 42;
    cmd.v_m_s = 0.25;
    cmd.state = EXPLORE_MOTION_CMD_T_STATE_TRAVEL;
    unsigned char buf[256];
    int n = explore_motion_cmd_t_encoded_size(&cmd);
    if (n <= 0 || n > (int)sizeof buf || explore_motion_cmd_t_encode(buf, 0, n, &cmd) != n) {
        fprintf(stderr, "consumer_types: encode failed\n");
        return 1;
    }
    explore_motion_cmd_t back;
    if (explore_motion_cmd_t_decode(buf, 0, n, &back) != n || back.seq != 42 ||
        back.v_m_s != 0.25 || back.state != EXPLORE_MOTION_CMD_T_STATE_TRAVEL) {
        fprintf(stderr, "consumer_types: decode failed\n");
        return 1;
    }
    explore_motion_cmd_t_decode_cleanup(&back);
    printf("consumer_types: round trip ok (%d bytes)\n", n);
    return 0;
}
