# The seed paper's published numbers, in one place (read by adcs_paper_report).
# settling_s: Section 4.2 (4.2.1.1, 4.2.1.2, 4.2.2.1, 4.2.2.2, 4.2.3.1, 4.2.4.1), case 1.
# control_effort, reaching_time_s: Table 4 (computed over 200 s; unit and band not given).
# Table 4 has no row for PD^beta-SMC with the modified reaching law.
scenario: nominal
presets:
  pd_smc:               {settling_s: 24.87, control_effort: 309.7, reaching_time_s: 25.779}
  pd_smc_sat:           {settling_s: 25.15, control_effort: 17.09, reaching_time_s: 66.251}
  pd_smc_modified:      {settling_s: 18.11, control_effort: 27.56, reaching_time_s: 23.477}
  pd_smc_modified_sat:  {control_effort: 156.2, reaching_time_s: 36.166}
  pd_beta_smc:          {settling_s: 29.53, control_effort: 30.0, reaching_time_s: 109.092}
  pd_beta_smc_sat:      {settling_s: 23.78, control_effort: 22.93, reaching_time_s: 29.196}
  pd_beta_smc_modified: {settling_s: 18.13}
