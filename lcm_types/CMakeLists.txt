# lcm_types/ — placeholder until the schema lands.
