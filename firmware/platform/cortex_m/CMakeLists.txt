# firmware/platform/cortex_m — placeholder.
