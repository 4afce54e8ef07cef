"""What is measured on a swing: the paper's checks, where the speed comes from, the objectives, the golfer's kinematics, a swing analysed for its report, the geometry readings' scores."""
