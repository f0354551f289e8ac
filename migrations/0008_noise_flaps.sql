-- 0008_noise_flaps: typed result columns for the carpet and skid-microphone acoustics of rotor
-- studies and for their trailing-edge flaps
-- (rotor model version 4, issue 16): the noise objective J_N of Eq. 7.2 and its smooth variant,
-- the loudest carpet point and where it is, the microphone's BVI level and its BPF harmonics
-- 6-17 (the control vector of active noise control, Eq. 7.67). Results without acoustics (other
-- conditions, [noise] enabled = false, earlier model versions) keep NULL, as do the flap columns of
-- rotors without [flaps].

ALTER TABLE result ADD COLUMN j_n REAL;  -- [Pa] sum of the carpet points' BVI-band rms pressures at or above threshold_db
ALTER TABLE result ADD COLUMN j_n_smooth REAL;  -- [Pa] j_n with a logistic soft threshold
ALTER TABLE result ADD COLUMN bvispl_max_db REAL;  -- [dB] highest carpet BVI level (6th-40th BPF) re 20 uPa
ALTER TABLE result ADD COLUMN bvispl_max_x REAL;  -- [m] its carpet position, x aft of the hub
ALTER TABLE result ADD COLUMN bvispl_max_y REAL;  -- [m] its carpet position, y to starboard
ALTER TABLE result ADD COLUMN bvispl_mic_db REAL;  -- [dB] BVI level at the skid microphone
ALTER TABLE result ADD COLUMN nh06 REAL;  -- [Pa] amplitude of BPF harmonic 6 at the skid microphone
ALTER TABLE result ADD COLUMN nh07 REAL;  -- [Pa] amplitude of BPF harmonic 7 at the skid microphone
ALTER TABLE result ADD COLUMN nh08 REAL;  -- [Pa] amplitude of BPF harmonic 8 at the skid microphone
ALTER TABLE result ADD COLUMN nh09 REAL;  -- [Pa] amplitude of BPF harmonic 9 at the skid microphone
ALTER TABLE result ADD COLUMN nh10 REAL;  -- [Pa] amplitude of BPF harmonic 10 at the skid microphone
ALTER TABLE result ADD COLUMN nh11 REAL;  -- [Pa] amplitude of BPF harmonic 11 at the skid microphone
ALTER TABLE result ADD COLUMN nh12 REAL;  -- [Pa] amplitude of BPF harmonic 12 at the skid microphone
ALTER TABLE result ADD COLUMN nh13 REAL;  -- [Pa] amplitude of BPF harmonic 13 at the skid microphone
ALTER TABLE result ADD COLUMN nh14 REAL;  -- [Pa] amplitude of BPF harmonic 14 at the skid microphone
ALTER TABLE result ADD COLUMN nh15 REAL;  -- [Pa] amplitude of BPF harmonic 15 at the skid microphone
ALTER TABLE result ADD COLUMN nh16 REAL;  -- [Pa] amplitude of BPF harmonic 16 at the skid microphone
ALTER TABLE result ADD COLUMN nh17 REAL;  -- [Pa] amplitude of BPF harmonic 17 at the skid microphone
ALTER TABLE result ADD COLUMN margin_noise REAL;  -- [-] j_n / j_n_limit - 1, the noise constraint ([noise] j_n_limit)
ALTER TABLE result ADD COLUMN flap_peak_deg REAL;  -- [deg] peak flap deflection over the revolution, all flaps
ALTER TABLE result ADD COLUMN flap_hinge_moment_peak REAL;  -- [N m] peak actuator (hinge) moment, all flaps
ALTER TABLE result ADD COLUMN flap_power_w REAL;  -- [W] mean actuator power of all flaps on all blades
